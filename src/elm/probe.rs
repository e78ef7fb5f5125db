//! A selection's second judge: what the fold networks say at points the caller chooses
//! for each fold (e.g. harmonic motions at the held-out groups' reduced velocities), scored
//! by the caller (e.g. against the derivatives the held-out records give).
//!
//! Why: the validation MSE of the forces weighs every row alike, so the large-amplitude
//! records and the stiffness part of the force decide it, while a user reads the
//! derivatives (damping terms included) at a reference amplitude of the trained ones. The
//! engine knows nothing of derivatives: it reads each fold network at the probe's inputs
//! for every (neurons, lambda) cell and hands the predictions back.

use faer::Mat;

/// The probe of a selection (see the module documentation).
pub trait Probe: Sync {
    /// The raw (unscaled) inputs at which the network of a fold that holds out the groups
    /// `held` is read: rows x the data's input columns. No rows: the fold is not probed.
    fn inputs(&self, held: &[usize]) -> Mat<f64>;

    /// The score (lower is better) of a fold network's predictions of target `target`
    /// (raw units) at [`Probe::inputs`]`(held)`, or `None` when there is nothing to judge.
    fn score(&self, held: &[usize], target: usize, predictions: &[f64]) -> Option<f64>;
}

/// How the selection weighs its two judges (when a probe is given).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Criterion {
    /// The validation MSE alone.
    Mse,
    /// The probe's score alone.
    Probe,
    /// Each cell's MSE and probe score, each over its best cell, added.
    Sum,
}

impl Criterion {
    /// The criterion grid `[neuron][lambda]` of a target from its mean MSE and mean probe
    /// score (`None`: no fold was probed).
    pub fn combine(self, mse: &[Vec<f64>], probe: Option<&[Vec<f64>]>) -> Vec<Vec<f64>> {
        let best = |g: &[Vec<f64>]| g.iter().flatten().copied().fold(f64::INFINITY, f64::min);
        let ratio = |g: &[Vec<f64>]| -> Vec<Vec<f64>> {
            let b = best(g).max(f64::MIN_POSITIVE);
            g.iter()
                .map(|r| r.iter().map(|v| v / b).collect())
                .collect()
        };
        match (self, probe) {
            (Criterion::Mse, _) | (_, None) => mse.to_vec(),
            (Criterion::Probe, Some(p)) => p.to_vec(),
            (Criterion::Sum, Some(p)) => {
                let (a, b) = (ratio(mse), ratio(p));
                a.iter()
                    .zip(&b)
                    .map(|(x, y)| x.iter().zip(y).map(|(u, v)| u + v).collect())
                    .collect()
            }
        }
    }
}
