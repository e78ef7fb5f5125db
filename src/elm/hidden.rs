//! The random hidden layer H = sigmoid(X~ W + b), or its amplitude-homogeneous variant
//! (see [`Features`]).

use super::activation::sigmoid;
use super::random::NormalStream;
use faer::reborrow::ReborrowMut;
use faer::{Mat, MatMut, MatRef, Par};

/// What the hidden neurons compute from the scaled inputs z (d of them).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Features {
    /// h_j = sigmoid(z . w_j + b_j), z the z-scored inputs (the classic ELM).
    Plain,
    /// h_j = r sigmoid((z / r) . w_j + r w_j,d+1 + b_j), with r = |z| / sqrt(d) and z the
    /// inputs divided by their RMS (no centring, so zero motion stays at the origin).
    ///
    /// Why: the inputs are the motion and its two derivatives, and a harmonic motion's
    /// frequency is only in the ratios between them, so a linear section's force is a
    /// degree-one homogeneous function of z whose gain depends on the direction z / r.
    /// Near z = 0 a smooth network is nearly linear and cannot have a direction-dependent
    /// gain: the plain layer fits small amplitudes (where flutter starts) worst. Here the
    /// neurons see the direction and the amplitude r separately and scale with r, so a
    /// linear section is represented equally well at every amplitude, and a non-linear
    /// one through the r input. Off the records' harmonic states (arbitrary motion) the
    /// direction input is untrained and the network extrapolates badly, so this is not
    /// the default. Measured in BENCHMARKS.md, "Homogeneous features".
    Homogeneous,
}

impl Features {
    /// Inputs the neurons' weights act on: d, or d + 1 with the amplitude.
    pub fn layer_inputs(self, inputs: usize) -> usize {
        match self {
            Features::Plain => inputs,
            Features::Homogeneous => inputs + 1,
        }
    }
}

/// Input weights W (layer inputs x neurons) and biases b, i.i.d. N(0, 1).
///
/// Invariant: the layer of `n` neurons drawn from a seed is the first `n` neurons of any
/// larger layer drawn from the same seed (each neuron draws its layer inputs' weights and then
/// its bias, in order). Model selection relies on this to treat every neuron count as a
/// leading block of one wide hidden matrix.
#[derive(Debug, Clone, PartialEq)]
pub struct HiddenLayer {
    inputs: usize,
    features: Features,
    /// Row-major `layer inputs x neurons`: the weights of input `d` are contiguous, so that the
    /// single-sample activation loop runs over neurons with unit stride.
    weights: Vec<f64>,
    bias: Vec<f64>,
}

impl HiddenLayer {
    /// Draws a layer of `neurons` neurons for `inputs` inputs from `seed`.
    pub fn random(inputs: usize, neurons: usize, seed: u64, features: Features) -> Self {
        let mut stream = NormalStream::new(seed);
        let width = features.layer_inputs(inputs);
        let mut weights = vec![0.0; width * neurons];
        let mut bias = vec![0.0; neurons];
        for j in 0..neurons {
            for d in 0..width {
                weights[d * neurons + j] = stream.next_normal();
            }
            bias[j] = stream.next_normal();
        }
        Self {
            inputs,
            features,
            weights,
            bias,
        }
    }

    /// A layer from its stored parts (row-major `layer inputs x neurons` weights and the
    /// biases); refused when the lengths do not fit together.
    pub fn from_parts(
        inputs: usize,
        features: Features,
        weights: Vec<f64>,
        bias: Vec<f64>,
    ) -> Result<Self, String> {
        let width = features.layer_inputs(inputs);
        if inputs == 0 || weights.len() != width * bias.len() {
            return Err(format!(
                "{} weights do not make {width} layer inputs x {} neurons",
                weights.len(),
                bias.len()
            ));
        }
        Ok(Self {
            inputs,
            features,
            weights,
            bias,
        })
    }

    /// What the neurons compute.
    pub fn features(&self) -> Features {
        self.features
    }

    /// The weights, row-major `layer inputs x neurons`.
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// The biases.
    pub fn bias(&self) -> &[f64] {
        &self.bias
    }

    /// Number of inputs.
    pub fn inputs(&self) -> usize {
        self.inputs
    }

    /// Number of neurons.
    pub fn neurons(&self) -> usize {
        self.bias.len()
    }

    /// The first `n` neurons (see the type's invariant).
    pub fn truncated(&self, n: usize) -> Self {
        let total = self.neurons();
        let n = n.min(total);
        let width = self.features.layer_inputs(self.inputs);
        let mut weights = Vec::with_capacity(width * n);
        for d in 0..width {
            weights.extend_from_slice(&self.weights[d * total..d * total + n]);
        }
        Self {
            inputs: self.inputs,
            features: self.features,
            weights,
            bias: self.bias[..n].to_vec(),
        }
    }

    /// Fills `out` (rows x k, k <= neurons) with the activations of the first `k` neurons
    /// for the scaled inputs `x` (rows x inputs). Columns are split across
    /// `par.degree()` threads.
    pub fn activate_into(&self, x: MatRef<'_, f64>, mut out: MatMut<'_, f64>, par: Par) {
        debug_assert!(x.ncols() == self.inputs && x.nrows() == out.nrows());
        match self.features {
            Features::Plain => self.activate_plain(x, out, par),
            Features::Homogeneous => {
                let d = self.inputs;
                let r: Vec<f64> = (0..x.nrows())
                    .map(|i| amplitude((0..d).map(|c| x[(i, c)]), d))
                    .collect();
                let xa = Mat::from_fn(x.nrows(), d + 1, |i, k| match k == d {
                    true => r[i],
                    false => direction(x[(i, k)], r[i]),
                });
                self.activate_plain(xa.as_ref(), out.rb_mut(), par);
                for c in 0..out.ncols() {
                    for (i, &ri) in r.iter().enumerate() {
                        out[(i, c)] *= ri;
                    }
                }
            }
        }
    }

    /// The activations of the neurons' own (layer) inputs.
    fn activate_plain(&self, x: MatRef<'_, f64>, out: MatMut<'_, f64>, par: Par) {
        let k = out.ncols();
        debug_assert!(k <= self.neurons() && x.ncols() == self.weights.len() / self.neurons());
        let threads = par.degree().clamp(1, k.max(1));
        if threads == 1 || x.nrows() * k < 65_536 {
            self.activate_cols(x, out, 0);
            return;
        }
        let chunk = k.div_ceil(threads);
        let mut parts = Vec::with_capacity(threads);
        let mut rest = out;
        let mut start = 0;
        while start < k {
            let width = chunk.min(k - start);
            let (head, tail) = rest.split_at_col_mut(width);
            parts.push((start, head));
            rest = tail;
            start += width;
        }
        rayon::scope(|s| {
            for (start, part) in parts {
                s.spawn(move |_| self.activate_cols(x, part, start));
            }
        });
    }

    fn activate_cols(&self, x: MatRef<'_, f64>, mut out: MatMut<'_, f64>, first: usize) {
        let total = self.neurons();
        let rows = x.nrows();
        let width = x.ncols();
        for c in 0..out.ncols() {
            let j = first + c;
            let b = self.bias[j];
            let col = out
                .rb_mut()
                .col_mut(c)
                .try_as_col_major_mut()
                .expect("column-major");
            let dst = col.as_slice_mut();
            dst.fill(b);
            for d in 0..width {
                let w = self.weights[d * total + j];
                let xd = x.col(d);
                for (i, v) in dst.iter_mut().enumerate().take(rows) {
                    *v = w.mul_add(xd[i], *v);
                }
            }
            for v in dst.iter_mut() {
                *v = sigmoid(*v);
            }
        }
    }

    /// Activations of all neurons for one scaled sample, written into `h`
    /// (length = neurons). Allocation-free; the loop over neurons vectorises. Always
    /// inlined, so that it is compiled for the caller's CPU features (the AVX-512
    /// version of [`crate::elm::Elm::predict_one`]).
    #[inline(always)]
    pub fn activate_one(&self, x: &[f64], h: &mut [f64]) {
        let n = self.neurons();
        debug_assert!(x.len() == self.inputs && h.len() == n);
        h.copy_from_slice(&self.bias);
        let add = |h: &mut [f64], d: usize, v: f64| {
            let w = &self.weights[d * n..(d + 1) * n];
            // Fused, as in the batch path, so that both give the same bits.
            for (hj, wj) in h.iter_mut().zip(w) {
                *hj = wj.mul_add(v, *hj);
            }
        };
        let r = match self.features {
            Features::Plain => {
                for (d, &xd) in x.iter().enumerate() {
                    add(h, d, xd);
                }
                1.0
            }
            Features::Homogeneous => {
                let d = self.inputs;
                let r = amplitude(x.iter().copied(), d);
                for (k, &xk) in x.iter().enumerate() {
                    add(h, k, direction(xk, r));
                }
                add(h, d, r);
                r
            }
        };
        for hj in h.iter_mut() {
            *hj = r * sigmoid(*hj);
        }
    }
}

/// r = |z| / sqrt(d): 1 in the RMS over the scaled records.
#[inline]
fn amplitude(z: impl Iterator<Item = f64>, d: usize) -> f64 {
    (z.map(|v| v * v).sum::<f64>() / d as f64).sqrt()
}

/// A direction component z / r of the homogeneous layer's input (0 at rest, where every
/// neuron's output r sigmoid(..) vanishes anyway).
#[inline]
fn direction(z: f64, r: f64) -> f64 {
    if r > 0.0 { z / r } else { 0.0 }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::Mat;

    const BOTH: [Features; 2] = [Features::Plain, Features::Homogeneous];

    #[test]
    fn smaller_layer_is_a_prefix_of_a_larger_one() {
        for f in BOTH {
            let big = HiddenLayer::random(3, 50, 7, f);
            let small = HiddenLayer::random(3, 20, 7, f);
            assert_eq!(big.truncated(20), small);
        }
    }

    #[test]
    fn batch_and_single_sample_activations_agree() {
        for f in BOTH {
            let layer = HiddenLayer::random(3, 300, 1, f);
            // Row 0 is the origin (r = 0), which the homogeneous layer maps to zero.
            let x = Mat::from_fn(400, 3, |i, j| ((i * 7 + j * 3) as f64 * 0.01).sin() * 2.0);
            let mut h = Mat::zeros(400, 300);
            layer.activate_into(x.as_ref(), h.as_mut(), Par::rayon(2));
            let mut one = vec![0.0; 300];
            for i in [0, 17, 399] {
                let xi: Vec<f64> = (0..3).map(|d| x[(i, d)]).collect();
                layer.activate_one(&xi, &mut one);
                for j in 0..300 {
                    assert!((one[j] - h[(i, j)]).abs() < 1e-15, "{f:?}");
                }
            }
        }
    }

    #[test]
    fn homogeneous_neurons_see_direction_and_amplitude_and_scale_with_it() {
        let layer = HiddenLayer::random(3, 40, 5, Features::Homogeneous);
        let (mut h, mut g) = (vec![0.0; 40], vec![0.0; 40]);
        layer.activate_one(&[0.0; 3], &mut h);
        assert!(h.iter().all(|&v| v == 0.0), "at rest every neuron is zero");
        // Two points on one ray: h / r differs only through the amplitude input, and
        // for the same r the neuron is r sigmoid(..) of the same argument.
        let z = [0.3, -1.2, 0.5];
        let r = amplitude(z.iter().copied(), 3);
        layer.activate_one(&z, &mut h);
        let plain = HiddenLayer::from_parts(
            4,
            Features::Plain,
            layer.weights().to_vec(),
            layer.bias().to_vec(),
        )
        .unwrap();
        let u = [z[0] / r, z[1] / r, z[2] / r, r];
        plain.activate_one(&u, &mut g);
        for (a, b) in h.iter().zip(&g) {
            assert!((a - r * b).abs() < 1e-15);
        }
    }
}
