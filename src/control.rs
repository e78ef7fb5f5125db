//! Cancellation and progress for long domain computations (training, flutter searches).
//!
//! The domain stays free of threads and channels: the caller hands in a flag it may set
//! and a callback it wants progress on; the computation polls the flag between units of
//! work: one simulation of a flutter search, one reduced velocity of an extraction, one
//! (fold, count) of a selection, one row block of a fit (at most 256 MiB of H). A fit's
//! final SVD or Cholesky solve is one faer call and runs to its end.

use std::sync::atomic::{AtomicBool, Ordering};

/// The work was cancelled by its caller.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Cancelled;

/// A progress callback taking the fraction done in [0, 1].
pub type ProgressFn<'a> = &'a (dyn Fn(f64) + Sync);

/// Cancellation flag and progress callback, both optional.
#[derive(Clone, Copy, Default)]
pub struct Control<'a> {
    cancel: Option<&'a AtomicBool>,
    progress: Option<ProgressFn<'a>>,
}

impl<'a> Control<'a> {
    /// No cancellation, no progress.
    pub fn none() -> Self {
        Self::default()
    }

    /// With a cancellation flag.
    pub fn with_cancel(mut self, flag: &'a AtomicBool) -> Self {
        self.cancel = Some(flag);
        self
    }

    /// With a progress callback.
    pub fn with_progress(mut self, f: ProgressFn<'a>) -> Self {
        self.progress = Some(f);
        self
    }

    /// Errs once the flag is set.
    pub fn checkpoint(&self) -> Result<(), Cancelled> {
        match self.cancel {
            Some(flag) if flag.load(Ordering::Relaxed) => Err(Cancelled),
            _ => Ok(()),
        }
    }

    /// Reports `fraction` (clamped to [0, 1]).
    pub fn report(&self, fraction: f64) {
        if let Some(f) = self.progress {
            f(fraction.clamp(0.0, 1.0));
        }
    }

    /// The parent's progress callback mapped into [start, start + span], for sub-tasks:
    /// `let sub = ctl.mapped(0.5, 0.5); ctl.with_progress(&sub)`.
    pub fn mapped(&self, start: f64, span: f64) -> impl Fn(f64) + Sync + 'a {
        let parent = self.progress;
        move |f| {
            if let Some(p) = parent {
                p((start + span * f.clamp(0.0, 1.0)).clamp(0.0, 1.0));
            }
        }
    }
}
