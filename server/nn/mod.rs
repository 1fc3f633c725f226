//! Small dense networks (ReLU MLPs) on nalgebra: the network and its training passes here, the
//! matrix kernels, the Adam optimiser and the ONNX export (model contract: `obs` f32 [N, D] →
//! `q_s` f32 [N, 4]) in their own modules.

mod adam;
mod kernels;
mod onnx;
mod onnx_proto;

pub use adam::Adam;
pub use onnx::{INPUT_NAME, OUTPUT_NAME, min_ensemble_onnx};

use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng, rngs::StdRng};

use kernels::{add_bias, matmul};

/// One fully connected layer: y = W·x + b.
#[derive(Debug, Clone, PartialEq)]
pub struct Dense {
    /// out × in
    pub w: DMatrix<f32>,
    pub b: DVector<f32>,
}

/// A multilayer perceptron with ReLU between layers and a linear output.
#[derive(Debug, Clone, PartialEq)]
pub struct Mlp {
    pub layers: Vec<Dense>,
}

impl Mlp {
    /// He-uniform initialised network with the given layer widths, deterministic in `seed`.
    pub fn seeded(widths: &[usize], seed: u64) -> Mlp {
        assert!(
            widths.len() >= 2,
            "an MLP needs an input and an output width"
        );
        let mut rng = StdRng::seed_from_u64(seed);
        let layers = widths
            .windows(2)
            .map(|io| {
                let (n_in, n_out) = (io[0], io[1]);
                let lim = (6.0 / n_in as f32).sqrt();
                Dense {
                    w: DMatrix::from_fn(n_out, n_in, |_, _| rng.random_range(-lim..lim)),
                    b: DVector::from_fn(n_out, |_, _| rng.random_range(-0.1..0.1)),
                }
            })
            .collect();
        Mlp { layers }
    }

    pub fn input_dim(&self) -> usize {
        self.layers[0].w.ncols()
    }

    pub fn output_dim(&self) -> usize {
        self.layers.last().expect("non-empty").w.nrows()
    }

    /// Forward pass on `rows` inputs stored row-major in `obs`; returns outputs row-major.
    pub fn forward(&self, obs: &[f32], rows: usize) -> Vec<f32> {
        let d = self.input_dim();
        assert_eq!(obs.len(), rows * d);
        // column-major d × rows is exactly the row-major rows × d buffer
        let mut x = DMatrix::from_column_slice(d, rows, obs);
        let last = self.layers.len() - 1;
        for (k, l) in self.layers.iter().enumerate() {
            let mut y = matmul(&l.w, false, &x, false);
            add_bias(&mut y, &l.b);
            if k < last {
                y.apply(|v| *v = v.max(0.0));
            }
            x = y;
        }
        x.as_slice().to_vec()
    }
}

/// The elementwise minimum of the members' outputs: what the ONNX model of
/// [`min_ensemble_onnx`] computes.
pub fn min_forward(members: &[Mlp], obs: &[f32], rows: usize) -> Vec<f32> {
    let mut out = members[0].forward(obs, rows);
    for m in &members[1..] {
        for (o, v) in out.iter_mut().zip(m.forward(obs, rows)) {
            *o = o.min(v);
        }
    }
    out
}

/// What a training forward pass keeps for the backward pass.
pub struct Cache {
    /// The input of each layer (columns are samples).
    inputs: Vec<DMatrix<f32>>,
    /// Pre-activations of the hidden layers.
    pre: Vec<DMatrix<f32>>,
}

impl Mlp {
    /// Forward pass on a D × B matrix of B samples; returns outputs × B.
    pub fn forward_cols(&self, x: &DMatrix<f32>) -> DMatrix<f32> {
        let last = self.layers.len() - 1;
        let mut cur = x.clone();
        for (k, l) in self.layers.iter().enumerate() {
            let mut y = matmul(&l.w, false, &cur, false);
            add_bias(&mut y, &l.b);
            if k < last {
                y.apply(|v| *v = v.max(0.0));
            }
            cur = y;
        }
        cur
    }

    /// Forward pass that keeps what `backward` needs.
    pub fn forward_train(&self, x: DMatrix<f32>) -> (DMatrix<f32>, Cache) {
        let last = self.layers.len() - 1;
        let mut inputs = Vec::with_capacity(self.layers.len());
        let mut pre = Vec::with_capacity(last);
        let mut cur = x;
        for (k, l) in self.layers.iter().enumerate() {
            let mut y = matmul(&l.w, false, &cur, false);
            add_bias(&mut y, &l.b);
            inputs.push(cur);
            if k < last {
                pre.push(y.clone());
                y.apply(|v| *v = v.max(0.0));
            }
            cur = y;
        }
        (cur, Cache { inputs, pre })
    }

    /// Gradients of the loss with respect to every weight, given dL/d(output).
    pub fn backward(&self, cache: &Cache, dout: DMatrix<f32>) -> Vec<Dense> {
        let n = self.layers.len();
        let mut grads: Vec<Dense> = Vec::with_capacity(n);
        let mut delta = dout;
        for k in (0..n).rev() {
            let l = &self.layers[k];
            let dw = matmul(&delta, false, &cache.inputs[k], true);
            let db = delta.column_sum();
            if k > 0 {
                let mut d_in = matmul(&l.w, true, &delta, false);
                let z = &cache.pre[k - 1];
                d_in.zip_apply(z, |d, z| {
                    if z <= 0.0 {
                        *d = 0.0
                    }
                });
                delta = d_in;
            }
            grads.push(Dense { w: dw, b: db });
        }
        grads.reverse();
        grads
    }

    /// The network that takes raw inputs x where this one takes x ⊙ `scale`.
    pub fn fold_input_scale(&self, scale: &[f32]) -> Mlp {
        let mut m = self.clone();
        for (c, &s) in scale.iter().enumerate() {
            m.layers[0].w.column_mut(c).scale_mut(s);
        }
        m
    }

    /// Moves every weight a fraction `tau` of the way towards `other`'s (a Polyak average).
    pub fn ema_toward(&mut self, other: &Mlp, tau: f32) {
        for (a, b) in self.layers.iter_mut().zip(&other.layers) {
            a.w.zip_apply(&b.w, |x, y| *x += tau * (y - *x));
            a.b.zip_apply(&b.b, |x, y| *x += tau * (y - *x));
        }
    }

    /// A network of the same shape with every weight zero (Adam's moments, gradient sums).
    pub fn zeros_like(&self) -> Mlp {
        Mlp {
            layers: self
                .layers
                .iter()
                .map(|l| Dense {
                    w: DMatrix::zeros(l.w.nrows(), l.w.ncols()),
                    b: DVector::zeros(l.b.len()),
                })
                .collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Backprop against central finite differences of a squared loss.
    #[test]
    fn gradients_match_finite_differences() {
        let net = Mlp::seeded(&[3, 5, 4, 2], 3);
        let x = DMatrix::from_fn(3, 4, |r, c| (r as f32 - 1.0) * 0.7 + c as f32 * 0.3);
        let loss = |n: &Mlp| -> f32 { n.forward_cols(&x).iter().map(|v| 0.5 * v * v).sum() };
        let (out, cache) = net.forward_train(x.clone());
        let grads = net.backward(&cache, out.clone());
        let h = 1e-3;
        for (k, g) in grads.iter().enumerate() {
            for idx in 0..g.w.len() {
                let mut p = net.clone();
                p.layers[k].w.as_mut_slice()[idx] += h;
                let mut m = net.clone();
                m.layers[k].w.as_mut_slice()[idx] -= h;
                let num = (loss(&p) - loss(&m)) / (2.0 * h);
                let ana = g.w.as_slice()[idx];
                assert!(
                    (num - ana).abs() < 2e-2 * (1.0 + num.abs()),
                    "layer {k} w[{idx}]: {num} vs {ana}"
                );
            }
        }
        // and the batch forward equals the row-major one
        let rows: Vec<f32> = x.as_slice().to_vec();
        assert_eq!(net.forward(&rows, 4), out.as_slice().to_vec());
    }

    #[test]
    fn adam_fits_a_line() {
        let mut net = Mlp::seeded(&[1, 16, 1], 1);
        let mut opt = Adam::new(&net, 1e-2, Some(10.0));
        let x = DMatrix::from_fn(1, 32, |_, c| c as f32 / 16.0 - 1.0);
        let y = x.map(|v| 3.0 * v - 0.5);
        for _ in 0..2000 {
            let (out, cache) = net.forward_train(x.clone());
            let d = (&out - &y) / 32.0;
            let g = net.backward(&cache, d);
            opt.step(&mut net, &g);
        }
        let err = (net.forward_cols(&x) - &y).abs().max();
        assert!(err < 0.05, "max error {err}");
    }
}
