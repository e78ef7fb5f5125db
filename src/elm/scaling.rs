//! Column standardisation (z-scores) of inputs and targets, stored with every model.

use faer::{MatMut, MatRef};

/// Per-column affine map x -> (x - mean) / scale.
#[derive(Debug, Clone, PartialEq)]
pub struct Standardizer {
    /// Column means.
    pub mean: Vec<f64>,
    /// Column standard deviations; 1 for a column of (nearly) zero variance, which then
    /// maps to zero instead of dividing by ~0.
    pub scale: Vec<f64>,
}

impl Standardizer {
    /// Fits the map to the columns of `data` (population standard deviation).
    pub fn fit(data: MatRef<'_, f64>) -> Self {
        let rows = data.nrows().max(1) as f64;
        let (mut mean, mut scale) = (Vec::new(), Vec::new());
        for col in data.col_iter() {
            let m = col.iter().sum::<f64>() / rows;
            let var = col.iter().map(|&x| (x - m) * (x - m)).sum::<f64>() / rows;
            let sd = var.sqrt();
            // Relative guard: a column constant up to rounding has sd ~ eps * |mean|.
            let guard = 1e-12 * m.abs().max(f64::MIN_POSITIVE);
            mean.push(m);
            scale.push(if sd > guard { sd } else { 1.0 });
        }
        Self { mean, scale }
    }

    /// The scale-only map x -> x / rms(x) (means 0), which keeps zero at zero: the
    /// homogeneous layer needs the origin of the motion where it is.
    pub fn fit_rms(data: MatRef<'_, f64>) -> Self {
        let rows = data.nrows().max(1) as f64;
        let scale = data
            .col_iter()
            .map(|col| {
                let rms = (col.iter().map(|&x| x * x).sum::<f64>() / rows).sqrt();
                if rms > 0.0 { rms } else { 1.0 }
            })
            .collect();
        Self {
            mean: vec![0.0; data.ncols()],
            scale,
        }
    }

    /// Writes the standardised `src` into `dst` (same shape).
    pub fn apply(&self, src: MatRef<'_, f64>, mut dst: MatMut<'_, f64>) {
        for (j, (m, s)) in self.mean.iter().zip(&self.scale).enumerate() {
            for i in 0..src.nrows() {
                dst[(i, j)] = (src[(i, j)] - m) / s;
            }
        }
    }

    /// Maps standardised values of column `j` back.
    #[inline]
    pub fn invert(&self, j: usize, z: f64) -> f64 {
        z * self.scale[j] + self.mean[j]
    }

    /// Standardises one value of column `j`.
    #[inline]
    pub fn forward(&self, j: usize, x: f64) -> f64 {
        (x - self.mean[j]) / self.scale[j]
    }
}
