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
            let mut y = &l.w * &x;
            for mut col in y.column_iter_mut() {
                col += &l.b;
            }
            if k < last {
                y.apply(|v| *v = v.max(0.0));
            }
            x = y;
        }
        x.as_slice().to_vec()
    }

    /// The network as an ONNX model (opset 17): Gemm/Relu nodes, weights as initializers.
    pub fn to_onnx(&self, producer: &str) -> Vec<u8> {
        let mut graph = GraphProto {
            name: "q_s".into(),
            ..Default::default()
        };
        let mut prev = INPUT_NAME.to_string();
        let last = self.layers.len() - 1;
        for (k, l) in self.layers.iter().enumerate() {
            let (wn, bn) = (format!("W{k}"), format!("b{k}"));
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
                OUTPUT_NAME.to_string()
            } else {
                format!("h{k}")
            };
            let mut gemm = NodeProto {
                op_type: "Gemm".into(),
                name: format!("gemm{k}"),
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
                let relu_out = format!("r{k}");
                graph.node.push(NodeProto {
                    op_type: "Relu".into(),
                    name: format!("relu{k}"),
                    input: vec![prev.clone()],
                    output: vec![relu_out.clone()],
                    ..Default::default()
                });
                prev = relu_out;
            }
        }
        graph.input.push(value_info(INPUT_NAME, self.input_dim()));
        graph
            .output
            .push(value_info(OUTPUT_NAME, self.output_dim()));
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
