//! aeroelm: extreme-learning-machine models of the self-excited aerodynamic loads of
//! bridge decks, Scanlan flutter derivatives and flutter prediction.
//!
//! Map of the crate (domain first; only `http` knows about JSON status codes and axum):
//! * [`elm`]: the learning engine, pure numerics (hidden layer, streaming QR/Gram,
//!   Tikhonov-SVD solve, grouped K-fold selection).
//! * [`aero`]: section models — records, features, the four component ELMs, prediction,
//!   Scanlan derivatives (per amplitude), harmonic content, and the oracles: the flat
//!   plate (Theodorsen, Wagner) and the non-linear plate (saturated Jones-Wagner).
//! * [`dynamics`]: the 2-DOF structure, time-domain flutter (Newmark with ELM forces) and
//!   its critical-speed search, response histories and limit cycles, frequency-domain
//!   flutter from derivative tables, multimode flutter of whole bridges.
//! * [`control`]: cancellation and progress handed into the long computations above.
//! * [`store`]: model files (own header + bincode 2), the folder store and the PostgreSQL
//!   store (every version, the shared job table) — the only I/O.
//! * [`http`]: the service edge — axum routes, problem details, jobs, metrics, the
//!   accept loop, and what replicas on one database share; the only module that knows
//!   JSON and status codes.
//! * [`plot`]: the SVG renderer every plot goes through (an answer format, like CSV).
//! * [`bundled`]: how the bundled flat-plate model is built.
//!
//! The binary (`src/main.rs`) only parses flags and wires these together.

pub mod aero;
pub mod bundled;
pub mod control;
pub mod dynamics;
pub mod elm;
pub mod http;
pub mod plot;
pub mod store;
