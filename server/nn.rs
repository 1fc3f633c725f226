//! Small dense networks (ReLU MLPs) on nalgebra, and their export to ONNX under the model
//! contract (`obs` f32 [N, D] → `q_s` f32 [N, 4]).

use nalgebra::{DMatrix, DVector};
use onnx_protobuf::{
    GraphProto, Message, ModelProto, NodeProto, OperatorSetIdProto, TensorProto, TensorShapeProto,
    TypeProto, ValueInfoProto,
    attribute_proto::AttributeType,
    tensor_proto::DataType,
    tensor_shape_proto::{Dimension, dimension},
    type_proto,
};
use rand::{Rng, SeedableRng, rngs::StdRng};

/// Name of the ONNX input.
pub const INPUT_NAME: &str = "obs";
/// Name of the ONNX output.
pub const OUTPUT_NAME: &str = "q_s";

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

    /// The network as an ONNX model (opset 17): Gemm/Relu nodes, weights as initializers.
    pub fn to_onnx(&self, producer: &str) -> Vec<u8> {
        min_ensemble_onnx(std::slice::from_ref(self), producer)
    }

    /// Appends this network's Gemm/Relu nodes to `graph`, reading `input` and writing `output`,
    /// with every name prefixed by `prefix`.
    fn push_nodes(&self, graph: &mut GraphProto, prefix: &str, input: &str, output: &str) {
        let mut prev = input.to_string();
        let last = self.layers.len() - 1;
        for (k, l) in self.layers.iter().enumerate() {
            let (wn, bn) = (format!("{prefix}W{k}"), format!("{prefix}b{k}"));
            // row-major out × in, as Gemm with transB = 1 expects
            let mut wdata = Vec::with_capacity(l.w.len());
            for r in 0..l.w.nrows() {
                wdata.extend(l.w.row(r).iter().copied());
            }
            graph.initializer.push(tensor(
                &wn,
                &[l.w.nrows() as i64, l.w.ncols() as i64],
                wdata,
            ));
            graph
                .initializer
                .push(tensor(&bn, &[l.b.len() as i64], l.b.as_slice().to_vec()));
            let out = if k == last {
                output.to_string()
            } else {
                format!("{prefix}h{k}")
            };
            let mut gemm = NodeProto {
                op_type: "Gemm".into(),
                name: format!("{prefix}gemm{k}"),
                input: vec![prev.clone(), wn, bn],
                output: vec![out.clone()],
                ..Default::default()
            };
            let mut trans_b = onnx_protobuf::AttributeProto {
                name: "transB".into(),
                i: 1,
                ..Default::default()
            };
            trans_b.type_ = AttributeType::INT.into();
            gemm.attribute.push(trans_b);
            graph.node.push(gemm);
            prev = out;
            if k < last {
                let relu_out = format!("{prefix}r{k}");
                graph.node.push(NodeProto {
                    op_type: "Relu".into(),
                    name: format!("{prefix}relu{k}"),
                    input: vec![prev.clone()],
                    output: vec![relu_out.clone()],
                    ..Default::default()
                });
                prev = relu_out;
            }
        }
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

/// Networks with the same input and output widths as one ONNX model (opset 17) whose output is
/// their elementwise minimum (a `Min` node over one Gemm/Relu branch per member). For Q_s, whose
/// values are ≤ 0, the minimum is the most pessimistic member: a move is cheap only when every
/// member says so. One member gives exactly [`Mlp::to_onnx`]'s graph.
pub fn min_ensemble_onnx(members: &[Mlp], producer: &str) -> Vec<u8> {
    assert!(!members.is_empty(), "an ensemble needs a member");
    let mut graph = GraphProto {
        name: "q_s".into(),
        ..Default::default()
    };
    if let [only] = members {
        only.push_nodes(&mut graph, "", INPUT_NAME, OUTPUT_NAME);
    } else {
        let mut outs = Vec::with_capacity(members.len());
        for (k, m) in members.iter().enumerate() {
            let prefix = format!("m{k}_");
            let out = format!("{prefix}q");
            m.push_nodes(&mut graph, &prefix, INPUT_NAME, &out);
            outs.push(out);
        }
        graph.node.push(NodeProto {
            op_type: "Min".into(),
            name: "min".into(),
            input: outs,
            output: vec![OUTPUT_NAME.into()],
            ..Default::default()
        });
    }
    graph
        .input
        .push(value_info(INPUT_NAME, members[0].input_dim()));
    graph
        .output
        .push(value_info(OUTPUT_NAME, members[0].output_dim()));
    let model = ModelProto {
        ir_version: 8,
        producer_name: producer.into(),
        graph: Some(graph).into(),
        opset_import: vec![OperatorSetIdProto {
            domain: String::new(),
            version: 17,
            ..Default::default()
        }],
        ..Default::default()
    };
    model
        .write_to_bytes()
        .expect("an in-memory ONNX model always serialises")
}

fn tensor(name: &str, dims: &[i64], data: Vec<f32>) -> TensorProto {
    TensorProto {
        name: name.into(),
        dims: dims.to_vec(),
        data_type: DataType::FLOAT as i32,
        float_data: data,
        ..Default::default()
    }
}

fn value_info(name: &str, width: usize) -> ValueInfoProto {
    let dims = vec![
        Dimension {
            value: Some(dimension::Value::DimParam("N".into())),
            ..Default::default()
        },
        Dimension {
            value: Some(dimension::Value::DimValue(width as i64)),
            ..Default::default()
        },
    ];
    let tensor_type = type_proto::Tensor {
        elem_type: DataType::FLOAT as i32,
        shape: Some(TensorShapeProto {
            dim: dims,
            ..Default::default()
        })
        .into(),
        ..Default::default()
    };
    ValueInfoProto {
        name: name.into(),
        type_: Some(TypeProto {
            value: Some(type_proto::Value::TensorType(tensor_type)),
            ..Default::default()
        })
        .into(),
        ..Default::default()
    }
}

/// What a training forward pass keeps for the backward pass.
pub struct Cache {
    /// The input of each layer (columns are samples).
    inputs: Vec<DMatrix<f32>>,
    /// Pre-activations of the hidden layers.
    pre: Vec<DMatrix<f32>>,
}

/// op(a) · op(b), where op transposes when asked, by one `sgemm` on strided views. nalgebra's `*`
/// runs a scalar loop when a side is ≤ 5 (the 4-action output layer, both ways) and copies every
/// `.transpose()`; those were a quarter of a training update.
fn matmul(a: &DMatrix<f32>, ta: bool, b: &DMatrix<f32>, tb: bool) -> DMatrix<f32> {
    // column-major: (r, c) at r + c·nrows
    let view = |m: &DMatrix<f32>, t: bool| {
        let (rs, cs) = (1isize, m.nrows() as isize);
        if t {
            (m.ncols(), m.nrows(), cs, rs)
        } else {
            (m.nrows(), m.ncols(), rs, cs)
        }
    };
    let (m, k, rsa, csa) = view(a, ta);
    let (k2, n, rsb, csb) = view(b, tb);
    assert_eq!(k, k2, "matmul: inner dimensions differ");
    let mut c = DMatrix::<f32>::zeros(m, n);
    if m == 0 || n == 0 {
        return c;
    }
    // SAFETY: the pointers and strides describe the three matrices' own buffers, which hold
    // m×k, k×n and m×n elements, and `c` is not aliased
    unsafe {
        matrixmultiply::sgemm(
            m,
            k,
            n,
            1.0,
            a.as_ptr(),
            rsa,
            csa,
            b.as_ptr(),
            rsb,
            csb,
            0.0,
            c.as_mut_ptr(),
            1,
            m as isize,
        );
    }
    c
}

fn add_bias(y: &mut DMatrix<f32>, b: &DVector<f32>) {
    for mut col in y.column_iter_mut() {
        col += b;
    }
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

/// The Adam optimiser (Kingma & Ba), with optional global gradient-norm clipping.
#[derive(Debug, Clone)]
pub struct Adam {
    pub lr: f32,
    pub beta1: f32,
    pub beta2: f32,
    pub eps: f32,
    pub clip_norm: Option<f32>,
    t: i32,
    m: Mlp,
    v: Mlp,
}

impl Adam {
    pub fn new(net: &Mlp, lr: f32, clip_norm: Option<f32>) -> Self {
        Adam {
            lr,
            beta1: 0.9,
            beta2: 0.999,
            eps: 1e-8,
            clip_norm,
            t: 0,
            m: net.zeros_like(),
            v: net.zeros_like(),
        }
    }

    /// Applies one update of `grads` to `net`; returns the gradient norm before clipping.
    pub fn step(&mut self, net: &mut Mlp, grads: &[Dense]) -> f32 {
        let norm = grads
            .iter()
            .map(|g| g.w.norm_squared() + g.b.norm_squared())
            .sum::<f32>()
            .sqrt();
        let scale = match self.clip_norm {
            Some(c) if norm > c => c / norm,
            _ => 1.0,
        };
        self.t += 1;
        let (b1, b2) = (self.beta1, self.beta2);
        let c1 = 1.0 - b1.powi(self.t);
        let c2 = 1.0 - b2.powi(self.t);
        let (lr, eps) = (self.lr, self.eps);
        let (inv_c1, inv_c2) = (1.0 / c1, 1.0 / c2);
        // The moments of weights whose gradient is always 0 (inputs that are 0 in every sample,
        // such as absent person slots) decay geometrically into subnormal floats, and x86 takes
        // a ~100-cycle assist on each of those: Adam was 40 % of an update. Flushing them to 0
        // changes nothing measurable (they are below 1.2e-38) and keeps the loop packed.
        let flush = |x: f32| if x.abs() < f32::MIN_POSITIVE { 0.0 } else { x };
        let upd = |p: &mut [f32], g: &[f32], m: &mut [f32], v: &mut [f32]| {
            for (((p, &g), m), v) in p.iter_mut().zip(g).zip(m.iter_mut()).zip(v.iter_mut()) {
                let g = flush(g * scale);
                *m = flush(b1 * *m + (1.0 - b1) * g);
                *v = flush(b2 * *v + (1.0 - b2) * g * g);
                *p -= lr * (*m * inv_c1) / ((*v * inv_c2).sqrt() + eps);
            }
        };
        for (((l, g), m), v) in net
            .layers
            .iter_mut()
            .zip(grads)
            .zip(self.m.layers.iter_mut())
            .zip(self.v.layers.iter_mut())
        {
            upd(
                l.w.as_mut_slice(),
                g.w.as_slice(),
                m.w.as_mut_slice(),
                v.w.as_mut_slice(),
            );
            upd(
                l.b.as_mut_slice(),
                g.b.as_slice(),
                m.b.as_mut_slice(),
                v.b.as_mut_slice(),
            );
        }
        norm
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
