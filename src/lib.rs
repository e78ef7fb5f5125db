//! aeroelm: extreme-learning-machine models of the self-excited aerodynamic loads of
//! bridge decks, Scanlan flutter derivatives and flutter prediction.
//!
//! Map of the crate (domain first; only `http` knows about JSON status codes and axum):
//! * [`elm`]: the learning engine, pure numerics.

pub mod aero;
pub mod bundled;
pub mod control;
pub mod dynamics;
pub mod elm;
pub mod http;
pub mod store;
