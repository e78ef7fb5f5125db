//! Structural dynamics and flutter: the 2-DOF structure, the frequency-domain solution
//! from derivative tables, the time-domain simulation with ELM forces, and multimode
//! flutter of whole bridges in modal space.

pub mod bridge;
pub mod cycle_bands;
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
pub mod trained;

use crate::control::Control;
use faer::Par;
use rayon::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};

/// `f` over `items` in order, on `par`'s threads (a pool of that many, built for the
/// call): the independent runs of a flutter search's scan, a diagram or a describing
/// function, each a tenth of a second or more of work, so the pool's cost is noise. On
/// this thread with `Par::Seq`, and when no threads can be had (the answer is the same,
/// later).
pub(crate) fn par_map<T: Sync, R: Send>(
    par: Par,
    items: &[T],
    f: impl Fn(&T) -> R + Sync + Send,
) -> Vec<R> {
    let pool = match par {
        Par::Seq => None,
        Par::Rayon(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n.get())
            .build()
            .ok(),
    };
    match pool {
        Some(pool) => pool.install(|| items.par_iter().map(f).collect()),
        None => items.iter().map(f).collect(),
    }
}

/// [`par_map`] of runs that report `ctl`'s progress as the share of runs finished, each
/// run handed `ctl` without its progress callback (runs in parallel have no common
/// sub-progress, and a run's own would restart the caller's at each run).
pub(crate) fn par_map_counted<'c, T: Sync, R: Send>(
    par: Par,
    items: &[T],
    ctl: Control<'c>,
    f: impl Fn(&T, Control<'c>) -> R + Sync + Send,
) -> Vec<R> {
    let quiet = ctl.with_progress(&|_| {});
    let done = AtomicUsize::new(0);
    par_map(par, items, |item| {
        let r = f(item, quiet);
        ctl.report((done.fetch_add(1, Ordering::Relaxed) + 1) as f64 / items.len() as f64);
        r
    })
}
