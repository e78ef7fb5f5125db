//! The random hidden layer H = sigmoid(X~ W + b).

use super::activation::sigmoid;
use super::random::NormalStream;
use faer::reborrow::ReborrowMut;
use faer::{MatMut, MatRef, Par};

/// Input weights W (inputs x neurons) and biases b, i.i.d. N(0, 1).
///
/// Invariant: the layer of `n` neurons drawn from a seed is the first `n` neurons of any
/// larger layer drawn from the same seed (each neuron draws its `inputs` weights and then
/// its bias, in order). Model selection relies on this to treat every neuron count as a
/// leading block of one wide hidden matrix.
#[derive(Debug, Clone, PartialEq)]
pub struct HiddenLayer {
    inputs: usize,
    /// Row-major `inputs x neurons`: the weights of input `d` are contiguous, so that the
    /// single-sample activation loop runs over neurons with unit stride.
    weights: Vec<f64>,
    bias: Vec<f64>,
}

impl HiddenLayer {
    /// Draws a layer of `neurons` neurons for `inputs` inputs from `seed`.
    pub fn random(inputs: usize, neurons: usize, seed: u64) -> Self {
        let mut stream = NormalStream::new(seed);
        let mut weights = vec![0.0; inputs * neurons];
        let mut bias = vec![0.0; neurons];
        for j in 0..neurons {
            for d in 0..inputs {
                weights[d * neurons + j] = stream.next_normal();
            }
            bias[j] = stream.next_normal();
        }
        Self {
            inputs,
            weights,
            bias,
        }
    }

    /// A layer from its stored parts (row-major `inputs x neurons` weights and the
    /// biases); refused when the lengths do not fit together.
    pub fn from_parts(inputs: usize, weights: Vec<f64>, bias: Vec<f64>) -> Result<Self, String> {
        if inputs == 0 || weights.len() != inputs * bias.len() {
            return Err(format!(
                "{} weights do not make {inputs} inputs x {} neurons",
                weights.len(),
                bias.len()
            ));
        }
        Ok(Self {
            inputs,
            weights,
            bias,
        })
    }

    /// The weights, row-major `inputs x neurons`.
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
        let mut weights = Vec::with_capacity(self.inputs * n);
        for d in 0..self.inputs {
            weights.extend_from_slice(&self.weights[d * total..d * total + n]);
        }
        Self {
            inputs: self.inputs,
            weights,
            bias: self.bias[..n].to_vec(),
        }
    }

    /// Fills `out` (rows x k, k <= neurons) with the activations of the first `k` neurons
    /// for the standardised inputs `x` (rows x inputs). Columns are split across
    /// `par.degree()` threads.
    pub fn activate_into(&self, x: MatRef<'_, f64>, out: MatMut<'_, f64>, par: Par) {
        let k = out.ncols();
        debug_assert!(k <= self.neurons() && x.ncols() == self.inputs && x.nrows() == out.nrows());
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
            for d in 0..self.inputs {
                let w = self.weights[d * total + j];
                let xd = x.col(d);
                for (i, v) in dst.iter_mut().enumerate().take(rows) {
                    *v += w * xd[i];
                }
            }
            for v in dst.iter_mut() {
                *v = sigmoid(*v);
            }
        }
    }

    /// Activations of all neurons for one standardised sample, written into `h`
    /// (length = neurons). Allocation-free; the loop over neurons vectorises.
    #[inline]
    pub fn activate_one(&self, x: &[f64], h: &mut [f64]) {
        let n = self.neurons();
        debug_assert!(x.len() == self.inputs && h.len() == n);
        h.copy_from_slice(&self.bias);
        for (d, &xd) in x.iter().enumerate() {
            let w = &self.weights[d * n..(d + 1) * n];
            for (hj, wj) in h.iter_mut().zip(w) {
                *hj += wj * xd;
            }
        }
        for hj in h.iter_mut() {
            *hj = sigmoid(*hj);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::Mat;

    #[test]
    fn smaller_layer_is_a_prefix_of_a_larger_one() {
        let big = HiddenLayer::random(3, 50, 7);
        let small = HiddenLayer::random(3, 20, 7);
        assert_eq!(big.truncated(20), small);
    }

    #[test]
    fn batch_and_single_sample_activations_agree() {
        let layer = HiddenLayer::random(3, 300, 1);
        let x = Mat::from_fn(400, 3, |i, j| ((i * 7 + j * 3) as f64 * 0.01).sin() * 2.0);
        let mut h = Mat::zeros(400, 300);
        layer.activate_into(x.as_ref(), h.as_mut(), Par::rayon(2));
        let mut one = vec![0.0; 300];
        for i in [0, 17, 399] {
            let xi: Vec<f64> = (0..3).map(|d| x[(i, d)]).collect();
            layer.activate_one(&xi, &mut one);
            for j in 0..300 {
                assert!((one[j] - h[(i, j)]).abs() < 1e-15);
            }
        }
    }
}
