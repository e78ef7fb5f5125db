//! Structural dynamics and flutter: the 2-DOF structure, the frequency-domain solution
//! from derivative tables, and the time-domain simulation with ELM forces.

pub mod frequency;
pub mod search;
pub mod spline;
pub mod structure;
pub mod time_domain;
