//! Small dense networks (ReLU MLPs) on nalgebra: the network and its training passes here, the
//! set encoder some of them begin with, the matrix kernels, the Adam optimiser and the ONNX
//! export (model contract: `obs` f32 [N, D] → `q_s` f32 [N, 4]) in their own modules.

mod adam;
mod kernels;
mod onnx;
mod onnx_proto;
mod set;

pub use adam::Adam;
pub use onnx::{INPUT_NAME, OUTPUT_NAME, OnnxReadError, members_from_onnx, min_ensemble_onnx};
pub use set::SetShape;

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

/// A multilayer perceptron with ReLU between layers and a linear output; with `set`, its first
/// [`SetShape::encoder_layers`] layers are a set encoder ([`set`]) that reads every person's
/// block of the input alike and max-pools them, and the rest (the trunk) read the row's head
/// beside the pooled embedding.
#[derive(Debug, Clone, PartialEq)]
pub struct Mlp {
    pub layers: Vec<Dense>,
    pub set: Option<SetShape>,
}

impl Mlp {
    /// He-uniform initialised network with the given layer widths, deterministic in `seed`.
    pub fn seeded(widths: &[usize], seed: u64) -> Mlp {
        assert!(
            widths.len() >= 2,
            "an MLP needs an input and an output width"
        );
        let mut rng = StdRng::seed_from_u64(seed);
        Mlp {
            layers: seeded_layers(widths, &mut rng),
            set: None,
        }
    }

    /// A network that begins with a set encoder: `encoder` widths after each person's block of
    /// `shape.per` values (the last is the embedding's), then `trunk` hidden widths after the
    /// head beside the embedding, then `outputs`. Deterministic in `seed`.
    pub fn seeded_set(
        shape: SetShape,
        encoder: &[usize],
        trunk: &[usize],
        outputs: usize,
        seed: u64,
    ) -> Mlp {
        assert!(!encoder.is_empty(), "a set encoder needs a layer");
        assert_eq!(shape.encoder_layers, encoder.len());
        let mut rng = StdRng::seed_from_u64(seed);
        let mut enc = vec![shape.per];
        enc.extend(encoder);
        let mut widths = vec![shape.head + encoder[encoder.len() - 1]];
        widths.extend(trunk);
        widths.push(outputs);
        let mut layers = seeded_layers(&enc, &mut rng);
        layers.extend(seeded_layers(&widths, &mut rng));
        Mlp {
            layers,
            set: Some(shape),
        }
    }

    pub fn input_dim(&self) -> usize {
        match self.set {
            Some(s) => s.dim(),
            None => self.layers[0].w.ncols(),
        }
    }

    pub fn output_dim(&self) -> usize {
        self.layers.last().expect("non-empty").w.nrows()
    }

    /// The layers after the set encoder (all of them without one).
    fn trunk(&self) -> &[Dense] {
        &self.layers[self.set.map_or(0, |s| s.encoder_layers)..]
    }

    /// Forward pass on `rows` inputs stored row-major in `obs`; returns outputs row-major.
    pub fn forward(&self, obs: &[f32], rows: usize) -> Vec<f32> {
        let d = self.input_dim();
        assert_eq!(obs.len(), rows * d);
        // column-major d × rows is exactly the row-major rows × d buffer
        let x = DMatrix::from_column_slice(d, rows, obs);
        self.forward_cols(&x).as_slice().to_vec()
    }
}

fn seeded_layers(widths: &[usize], rng: &mut StdRng) -> Vec<Dense> {
    widths
        .windows(2)
        .map(|io| {
            let (n_in, n_out) = (io[0], io[1]);
            let lim = (6.0 / n_in as f32).sqrt();
            Dense {
                w: DMatrix::from_fn(n_out, n_in, |_, _| rng.random_range(-lim..lim)),
                b: DVector::from_fn(n_out, |_, _| rng.random_range(-0.1..0.1)),
            }
        })
        .collect()
}

/// What [`stack_forward`] keeps for a backward pass: each layer's input, and each ReLU'd
/// layer's pre-activation.
type Kept<'a> = (&'a mut Vec<DMatrix<f32>>, &'a mut Vec<DMatrix<f32>>);

/// Runs `layers` on `x` (columns are samples), ReLU after every layer but the last (and after
/// the last too with `relu_last`); with `keep`, pushes each layer's input and each ReLU'd
/// layer's pre-activation for the backward pass.
fn stack_forward(
    layers: &[Dense],
    x: DMatrix<f32>,
    relu_last: bool,
    mut keep: Option<Kept<'_>>,
) -> DMatrix<f32> {
    let last = layers.len() - 1;
    let mut cur = x;
    for (k, l) in layers.iter().enumerate() {
        let mut y = matmul(&l.w, false, &cur, false);
        add_bias(&mut y, &l.b);
        let relu = k < last || relu_last;
        if let Some((inputs, pre)) = keep.as_mut() {
            inputs.push(cur);
            if relu {
                pre.push(y.clone());
            }
        }
        if relu {
            y.apply(|v| *v = v.max(0.0));
        }
        cur = y;
    }
    cur
}

/// Gradients of `layers` given dL/d(the last layer's pre-activation), from the inputs and the
/// hidden pre-activations [`stack_forward`] kept; with `input_grad`, also dL/d(the input).
fn stack_backward(
    layers: &[Dense],
    inputs: &[DMatrix<f32>],
    pre: &[DMatrix<f32>],
    dout: DMatrix<f32>,
    input_grad: bool,
) -> (Vec<Dense>, Option<DMatrix<f32>>) {
    let n = layers.len();
    let mut grads: Vec<Dense> = Vec::with_capacity(n);
    let mut delta = dout;
    let mut d_input = None;
    for k in (0..n).rev() {
        let l = &layers[k];
        let dw = matmul(&delta, false, &inputs[k], true);
        let db = delta.column_sum();
        if k > 0 {
            let mut d_in = matmul(&l.w, true, &delta, false);
            let z = &pre[k - 1];
            d_in.zip_apply(z, |d, z| {
                if z <= 0.0 {
                    *d = 0.0
                }
            });
            delta = d_in;
        } else if input_grad {
            d_input = Some(matmul(&l.w, true, &delta, false));
        }
        grads.push(Dense { w: dw, b: db });
    }
    grads.reverse();
    (grads, d_input)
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
    /// The input of each trunk layer (columns are samples).
    inputs: Vec<DMatrix<f32>>,
    /// Pre-activations of the trunk's hidden layers.
    pre: Vec<DMatrix<f32>>,
    /// The set encoder's, when there is one.
    set: Option<set::SetCache>,
}

impl Mlp {
    /// Forward pass on a D × B matrix of B samples; returns outputs × B.
    pub fn forward_cols(&self, x: &DMatrix<f32>) -> DMatrix<f32> {
        let input = match self.set {
            Some(s) => set::encode(&self.layers[..s.encoder_layers], s, x, false).0,
            None => x.clone(),
        };
        stack_forward(self.trunk(), input, false, None)
    }

    /// Forward pass that keeps what `backward` needs.
    pub fn forward_train(&self, x: DMatrix<f32>) -> (DMatrix<f32>, Cache) {
        let (input, set) = match self.set {
            Some(s) => {
                let (t, c) = set::encode(&self.layers[..s.encoder_layers], s, &x, true);
                (t, c)
            }
            None => (x, None),
        };
        let (mut inputs, mut pre) = (Vec::new(), Vec::new());
        let out = stack_forward(self.trunk(), input, false, Some((&mut inputs, &mut pre)));
        (out, Cache { inputs, pre, set })
    }

    /// Gradients of the loss with respect to every weight (in `layers`' order), given
    /// dL/d(output).
    pub fn backward(&self, cache: &Cache, dout: DMatrix<f32>) -> Vec<Dense> {
        let (trunk, d_in) = stack_backward(
            self.trunk(),
            &cache.inputs,
            &cache.pre,
            dout,
            self.set.is_some(),
        );
        match (self.set, &cache.set, d_in) {
            (Some(s), Some(c), Some(d_in)) => {
                let mut grads = set::backward(&self.layers[..s.encoder_layers], s, c, &d_in);
                grads.extend(trunk);
                grads
            }
            _ => trunk,
        }
    }

    /// The network that takes raw inputs x where this one takes x ⊙ `scale`. With a set
    /// encoder, every person's block must have the same scale (the encoder reads them alike).
    pub fn fold_input_scale(&self, scale: &[f32]) -> Mlp {
        assert_eq!(scale.len(), self.input_dim());
        let mut m = self.clone();
        match self.set {
            None => {
                for (c, &s) in scale.iter().enumerate() {
                    m.layers[0].w.column_mut(c).scale_mut(s);
                }
            }
            Some(shape) => {
                let person = &scale[shape.head..shape.head + shape.per];
                assert!(
                    scale[shape.head..].chunks(shape.per).all(|b| b == person),
                    "every person's block has the same scale"
                );
                for (c, &s) in person.iter().enumerate() {
                    m.layers[0].w.column_mut(c).scale_mut(s);
                }
                let first = &mut m.layers[shape.encoder_layers].w;
                for (c, &s) in scale[..shape.head].iter().enumerate() {
                    first.column_mut(c).scale_mut(s);
                }
            }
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
            set: self.set,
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

    /// Checks `net`'s backprop on `x` against central finite differences of a squared loss,
    /// weight by weight, and that the batch forward pass equals the row-major one; returns the
    /// gradients.
    pub(super) fn check_gradients(net: &Mlp, x: &DMatrix<f32>) -> Vec<Dense> {
        let loss = |n: &Mlp| -> f32 { n.forward_cols(x).iter().map(|v| 0.5 * v * v).sum() };
        let (out, cache) = net.forward_train(x.clone());
        let grads = net.backward(&cache, out.clone());
        assert_eq!(grads.len(), net.layers.len());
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
        let rows: Vec<f32> = x.as_slice().to_vec();
        assert_eq!(net.forward(&rows, x.ncols()), out.as_slice().to_vec());
        grads
    }

    /// Backprop against central finite differences of a squared loss.
    #[test]
    fn gradients_match_finite_differences() {
        let net = Mlp::seeded(&[3, 5, 4, 2], 3);
        let x = DMatrix::from_fn(3, 4, |r, c| (r as f32 - 1.0) * 0.7 + c as f32 * 0.3);
        check_gradients(&net, &x);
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
