//! ONNX export of the networks (opset 17): Gemm/Relu per layer, weights as initializers, and a
//! `Min` node over the members of an ensemble.

use prost::Message;

use super::onnx_proto::{
    ATTRIBUTE_INT, AttributeProto, Dimension, DimensionValue, FLOAT, GraphProto, ModelProto,
    NodeProto, OperatorSetIdProto, TensorProto, TensorShapeProto, TypeProto, TypeProtoTensor,
    ValueInfoProto,
};

use super::Mlp;

/// Name of the ONNX input.
pub const INPUT_NAME: &str = "obs";
/// Name of the ONNX output.
pub const OUTPUT_NAME: &str = "q_s";

impl Mlp {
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
            gemm.attribute.push(AttributeProto {
                name: "transB".into(),
                i: 1,
                r#type: ATTRIBUTE_INT,
            });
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
        graph: Some(graph),
        opset_import: vec![OperatorSetIdProto {
            domain: String::new(),
            version: 17,
        }],
    };
    model.encode_to_vec()
}

fn tensor(name: &str, dims: &[i64], data: Vec<f32>) -> TensorProto {
    TensorProto {
        name: name.into(),
        dims: dims.to_vec(),
        data_type: FLOAT,
        float_data: data,
    }
}

fn value_info(name: &str, width: usize) -> ValueInfoProto {
    let dim = vec![
        Dimension {
            value: Some(DimensionValue::DimParam("N".into())),
        },
        Dimension {
            value: Some(DimensionValue::DimValue(width as i64)),
        },
    ];
    ValueInfoProto {
        name: name.into(),
        r#type: Some(TypeProto {
            tensor_type: Some(TypeProtoTensor {
                elem_type: FLOAT,
                shape: Some(TensorShapeProto { dim }),
            }),
        }),
    }
}
