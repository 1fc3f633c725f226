//! The set encoder: one small network applied alike to every person's block of a row, its
//! embeddings max-pooled over the people present, so a row is read the same whatever the
//! people's order and however many of its blocks are filled (Deep Sets / PointNet pooling, the
//! per-person embedding of CrowdNav's SARL without its attention).
//!
//! Its gradient is the dense layers' own, summed over the people, routed through the max to
//! the person that gave each pooled value: nothing beyond the dense layers and a max, checked
//! against finite differences below like the rest of [`super`]; the ONNX graph it exports is
//! checked against [`super::Mlp::forward`] through ONNX Runtime (tests/onnx.rs).

use nalgebra::DMatrix;

use super::{Dense, stack_backward, stack_forward};

/// How a row splits for a set encoder: `head` values read by the trunk, then `people` blocks
/// of `per` values, each block's first value 1 for a person there and 0 for an empty block
/// (all of whose values are then 0).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SetShape {
    pub head: usize,
    pub per: usize,
    pub people: usize,
    /// How many of the network's first layers are the encoder's (ReLU after each, so every
    /// embedding value is ≥ 0 and an empty block's 0 never exceeds a person's).
    pub encoder_layers: usize,
}

impl SetShape {
    /// The row's width.
    pub fn dim(&self) -> usize {
        self.head + self.people * self.per
    }
}

/// No person present: nothing to route a pooled value's gradient to.
const NOBODY: u32 = u32::MAX;

/// What the encoder keeps for its backward pass.
pub(super) struct SetCache {
    inputs: Vec<DMatrix<f32>>,
    pre: Vec<DMatrix<f32>>,
    /// Per (embedding value, sample): the encoded column whose value was pooled, or
    /// [`NOBODY`].
    argmax: Vec<u32>,
    /// The encoded columns (people present), of all samples.
    columns: usize,
    rows: usize,
}

/// The trunk's input for `x` (D × B): the head's rows, then the embedding max-pooled over the
/// people present (0 with nobody), (head + E) × B; with `keep`, what [`backward`] needs. Only
/// the blocks of people present are encoded: an empty block's embedding is never pooled, and a
/// queue of 4 in a 16-block row costs a quarter of a full one.
pub(super) fn encode(
    encoder: &[Dense],
    s: SetShape,
    x: &DMatrix<f32>,
    keep: bool,
) -> (DMatrix<f32>, Option<SetCache>) {
    assert_eq!(x.nrows(), s.dim(), "a set row's width");
    let b = x.ncols();
    // every present person's block as a column, and the sample it is of
    let mut blocks = Vec::with_capacity(s.per * s.people * b);
    let mut owner: Vec<u32> = Vec::with_capacity(s.people * b);
    for c in 0..b {
        for block in x.column(c).as_slice()[s.head..].chunks_exact(s.per) {
            if block[0] > 0.5 {
                blocks.extend_from_slice(block);
                owner.push(c as u32);
            }
        }
    }
    let m = owner.len();
    let e = encoder[encoder.len() - 1].w.nrows();
    let mut out = DMatrix::<f32>::zeros(s.head + e, b);
    for c in 0..b {
        out.column_mut(c).as_mut_slice()[..s.head]
            .copy_from_slice(&x.column(c).as_slice()[..s.head]);
    }
    let mut argmax = vec![NOBODY; e * b];
    let (mut inputs, mut pre) = (Vec::new(), Vec::new());
    if m > 0 {
        let xp = DMatrix::from_vec(s.per, m, blocks);
        let emb = stack_forward(encoder, xp, true, keep.then_some((&mut inputs, &mut pre)));
        for (k, &c) in owner.iter().enumerate() {
            let c = c as usize;
            for r in 0..e {
                let v = emb[(r, k)];
                let at = &mut argmax[r + c * e];
                if *at == NOBODY || v > out[(s.head + r, c)] {
                    out[(s.head + r, c)] = v;
                    *at = k as u32;
                }
            }
        }
    }
    let cache = keep.then_some(SetCache {
        inputs,
        pre,
        argmax,
        columns: m,
        rows: e,
    });
    (out, cache)
}

/// The encoder's gradients given dL/d(the trunk's input) ((head + E) × B).
pub(super) fn backward(
    encoder: &[Dense],
    s: SetShape,
    cache: &SetCache,
    d_trunk_in: &DMatrix<f32>,
) -> Vec<Dense> {
    let (e, b) = (cache.rows, d_trunk_in.ncols());
    if cache.columns == 0 {
        // nobody in the batch: the encoder had no part in the loss
        return encoder
            .iter()
            .map(|l| Dense {
                w: DMatrix::zeros(l.w.nrows(), l.w.ncols()),
                b: nalgebra::DVector::zeros(l.b.len()),
            })
            .collect();
    }
    let mut d_emb = DMatrix::<f32>::zeros(e, cache.columns);
    for c in 0..b {
        for r in 0..e {
            let at = cache.argmax[r + c * e];
            if at != NOBODY {
                d_emb[(r, at as usize)] = d_trunk_in[(s.head + r, c)];
            }
        }
    }
    // through the last encoder layer's ReLU, to its pre-activation
    let last = cache
        .pre
        .last()
        .expect("the encoder's last layer is ReLU'd");
    d_emb.zip_apply(last, |d, z| {
        if z <= 0.0 {
            *d = 0.0
        }
    });
    stack_backward(encoder, &cache.inputs, &cache.pre, d_emb, false).0
}

#[cfg(test)]
mod tests {
    use super::super::Mlp;
    use super::*;

    fn shape() -> SetShape {
        SetShape {
            head: 3,
            per: 4,
            people: 3,
            encoder_layers: 2,
        }
    }

    /// Samples with 0–3 people: a present block's first value 1, an absent block all 0.
    fn samples() -> DMatrix<f32> {
        let s = shape();
        DMatrix::from_fn(s.dim(), 5, |r, c| {
            if r < s.head {
                return (r as f32 - 1.0) * 0.6 + c as f32 * 0.2;
            }
            let (j, k) = ((r - s.head) / s.per, (r - s.head) % s.per);
            if j >= c % 4 {
                0.0
            } else if k == 0 {
                1.0
            } else {
                ((r * 7 + c * 3) % 11) as f32 * 0.3 - 1.5
            }
        })
    }

    #[test]
    fn gradients_match_finite_differences() {
        let net = Mlp::seeded_set(shape(), &[6, 5], &[7], 2, 3);
        let x = samples();
        let grads = super::super::tests::check_gradients(&net, &x);
        // the encoder's layers got gradient through the max (not only the trunk)
        assert!(grads[0].w.iter().any(|v| *v != 0.0) && grads[1].w.iter().any(|v| *v != 0.0));
        // a batch with nobody in it: the encoder gets no gradient, the trunk its own
        let nobody = x.columns(0, 1).into_owned();
        let (out, cache) = net.forward_train(nobody);
        let grads = net.backward(&cache, out);
        assert!(grads[..2].iter().all(|g| g.w.iter().all(|v| *v == 0.0)));
        assert!(grads[2].w.iter().any(|v| *v != 0.0));
    }

    #[test]
    fn the_order_of_the_people_and_empty_blocks_do_not_matter() {
        let s = shape();
        let net = Mlp::seeded_set(s, &[6, 5], &[7], 2, 9);
        let x = samples();
        let col = 3; // three people
        let base = net.forward_cols(&x.columns(col, 1).into_owned());
        // the people reversed
        let mut y = x.columns(col, 1).into_owned();
        for k in 0..s.per {
            let (a, b) = (s.head + k, s.head + 2 * s.per + k);
            y.swap_rows(a, b);
        }
        assert_ne!(y, x.columns(col, 1).into_owned());
        assert!((net.forward_cols(&y) - &base).abs().max() < 1e-6);
        // two of the three removed changes the output; an absent block's values are not read
        let mut z = x.columns(col, 1).into_owned();
        z.rows_mut(s.head + s.per, 2 * s.per).fill(0.0);
        assert!((net.forward_cols(&z) - &base).abs().max() > 1e-4);
        let mut w = z.clone();
        w[(s.head + 2 * s.per + 1, 0)] = 5.0; // its present flag stays 0
        assert_eq!(net.forward_cols(&w), net.forward_cols(&z));
    }

    #[test]
    fn a_folded_scale_equals_scaling_the_input() {
        let s = shape();
        let net = Mlp::seeded_set(s, &[6, 5], &[7], 2, 4);
        let mut scale = vec![0.5f32, 2.0, 1.5];
        for _ in 0..s.people {
            scale.extend_from_slice(&[1.0, 0.25, 3.0, 1.0]);
        }
        let x = samples();
        let scaled = DMatrix::from_fn(x.nrows(), x.ncols(), |r, c| x[(r, c)] * scale[r]);
        let folded = net.fold_input_scale(&scale);
        assert!(
            (folded.forward_cols(&x) - net.forward_cols(&scaled))
                .abs()
                .max()
                < 1e-5
        );
    }
}
