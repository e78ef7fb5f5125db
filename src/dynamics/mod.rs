//! Structural dynamics and flutter: the 2-DOF structure, the frequency-domain solution
//! from derivative tables, the time-domain simulation with ELM forces, and multimode
//! flutter of whole bridges in modal space.

pub mod bridge;
pub mod describing;
pub mod diagram;
pub mod frequency;
pub mod integrator;
pub mod interval;
pub mod modal;
pub mod multimode;
pub mod pencil;
pub mod response;
pub mod scanlan;
pub mod search;
pub mod spline;
pub mod start;
pub mod structure;
pub mod time_domain;
