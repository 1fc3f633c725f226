//! ONNX export of the networks (opset 17): Gemm/Relu per layer, weights as initializers, a set
//! encoder over the people present (gathered, encoded, scattered back and max-pooled) beside the
//! row's head, and a `Min` node over the members of an ensemble; and the networks read back
//! from such a file, so a model can be written anew by today's exporter.

use prost::Message;

use super::onnx_proto::{
    ATTRIBUTE_INT, ATTRIBUTE_INTS, AttributeProto, Dimension, DimensionValue, FLOAT, GraphProto,
    INT64, ModelProto, NodeProto, OperatorSetIdProto, TensorProto, TensorShapeProto, TypeProto,
    TypeProtoTensor, ValueInfoProto,
};

use nalgebra::{DMatrix, DVector};

use super::{Dense, Mlp, SetShape};

/// Name of the ONNX input.
pub const INPUT_NAME: &str = "obs";
/// Name of the ONNX output.
pub const OUTPUT_NAME: &str = "q_s";

impl Mlp {
    /// The network as an ONNX model (opset 17): Gemm/Relu nodes, weights as initializers.
    pub fn to_onnx(&self, producer: &str) -> Vec<u8> {
        min_ensemble_onnx(std::slice::from_ref(self), producer)
    }

    /// Appends this network's nodes to `graph`, reading `input` and writing `output`, with
    /// every name prefixed by `prefix`.
    fn push_nodes(&self, graph: &mut GraphProto, prefix: &str, input: &str, output: &str) {
        let Some(s) = self.set else {
            push_dense(graph, &self.layers, false, prefix, input, output);
            return;
        };
        let n = |name: &str| format!("{prefix}{name}");
        let ints = |graph: &mut GraphProto, name: &str, v: &[i64]| {
            graph.initializer.push(TensorProto {
                name: n(name),
                dims: vec![v.len() as i64],
                data_type: INT64,
                int64_data: v.to_vec(),
                ..Default::default()
            });
        };
        let (head, dim, per) = (s.head as i64, s.dim() as i64, s.per as i64);
        let emb = self.layers[s.encoder_layers - 1].w.nrows() as i64;
        ints(graph, "c_0", &[0]);
        ints(graph, "c_1", &[1]);
        ints(graph, "c_head", &[head]);
        ints(graph, "c_dim", &[dim]);
        ints(graph, "c_blocks", &[-1, per]);
        ints(graph, "c_pooled", &[-1, s.people as i64, emb]);
        let node = |op: &str, name: &str, inputs: &[String], out: &str| NodeProto {
            op_type: op.into(),
            name: n(name),
            input: inputs.to_vec(),
            output: vec![n(out)],
            ..Default::default()
        };
        // head [N, head] and the people's blocks, one a row: [N·P, per] (row n·P + j is person
        // j of row n, as a row-major [N, P·per] reshaped)
        let obs = input.to_string();
        graph.node.push(node(
            "Slice",
            "head",
            &[obs.clone(), n("c_0"), n("c_head"), n("c_1")],
            "head",
        ));
        graph.node.push(node(
            "Slice",
            "people",
            &[obs, n("c_head"), n("c_dim"), n("c_1")],
            "people",
        ));
        graph.node.push(node(
            "Reshape",
            "blocks",
            &[n("people"), n("c_blocks")],
            "blocks",
        ));
        // each block's present flag, [N·P, 1]. Only the blocks of people present are encoded
        // (gathered by their flags, encoded, scattered back into zeros): a row's empty blocks
        // — most of them, where a few people are within reach — cost nothing, as in the Rust
        // pass. An empty block's embedding is 0, and as every embedding is ≥ 0 (ReLU'd) the max
        // over the row's blocks is the max over the people present, 0 with nobody.
        graph.node.push(node(
            "Slice",
            "present",
            &[n("blocks"), n("c_0"), n("c_1"), n("c_1")],
            "present",
        ));
        ints(graph, "c_flat", &[-1]);
        ints(graph, "c_emb", &[emb]);
        graph.node.push(node(
            "Reshape",
            "flags",
            &[n("present"), n("c_flat")],
            "flags",
        ));
        // NonZero gives [1, M]; GatherND and ScatterND want [M, 1]
        graph
            .node
            .push(node("NonZero", "nonzero", &[n("flags")], "nonzero"));
        graph
            .node
            .push(node("Transpose", "which", &[n("nonzero")], "which"));
        graph.node.push(node(
            "GatherND",
            "gather",
            &[n("blocks"), n("which")],
            "present_blocks",
        ));
        push_dense(
            graph,
            &self.layers[..s.encoder_layers],
            true,
            &n("enc_"),
            &n("present_blocks"),
            &n("emb"),
        );
        // zeros [N·P, E], the present people's embeddings in their blocks' rows
        graph
            .node
            .push(node("Shape", "shape", &[n("present")], "shape"));
        graph.node.push(node(
            "Slice",
            "blocks_n",
            &[n("shape"), n("c_0"), n("c_1"), n("c_0")],
            "blocks_n",
        ));
        let mut zshape = node(
            "Concat",
            "zeros_shape",
            &[n("blocks_n"), n("c_emb")],
            "zeros_shape",
        );
        zshape.attribute.push(int_attr("axis", 0));
        graph.node.push(zshape);
        graph.node.push(node(
            "ConstantOfShape",
            "zeros",
            &[n("zeros_shape")],
            "zeros",
        ));
        graph.node.push(node(
            "ScatterND",
            "scatter",
            &[n("zeros"), n("which"), n("emb")],
            "masked",
        ));
        graph.node.push(node(
            "Reshape",
            "per_row",
            &[n("masked"), n("c_pooled")],
            "per_row",
        ));
        let mut pool = node("ReduceMax", "pool", &[n("per_row")], "pooled");
        pool.attribute.push(AttributeProto {
            name: "axes".into(),
            ints: vec![1],
            r#type: ATTRIBUTE_INTS,
            ..Default::default()
        });
        pool.attribute.push(int_attr("keepdims", 0));
        graph.node.push(pool);
        let mut cat = node("Concat", "concat", &[n("head"), n("pooled")], "trunk_in");
        cat.attribute.push(int_attr("axis", 1));
        graph.node.push(cat);
        push_dense(
            graph,
            &self.layers[s.encoder_layers..],
            false,
            &n("trunk_"),
            &n("trunk_in"),
            output,
        );
    }
}

/// Appends Gemm nodes of `layers` to `graph` with Relu between them (and after the last with
/// `relu_last`), reading `input` and writing `output`, every name prefixed by `prefix`.
fn push_dense(
    graph: &mut GraphProto,
    layers: &[Dense],
    relu_last: bool,
    prefix: &str,
    input: &str,
    output: &str,
) {
    let mut prev = input.to_string();
    let last = layers.len() - 1;
    for (k, l) in layers.iter().enumerate() {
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
        let relu = k < last || relu_last;
        let out = if k == last && !relu {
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
        gemm.attribute.push(int_attr("transB", 1));
        graph.node.push(gemm);
        prev = out;
        if relu {
            let relu_out = if k == last {
                output.to_string()
            } else {
                format!("{prefix}r{k}")
            };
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
        ..Default::default()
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

/// Why an ONNX file could not be read back as networks.
#[derive(Debug, thiserror::Error)]
pub enum OnnxReadError {
    #[error("not an ONNX model: {0}")]
    Decode(#[from] prost::DecodeError),
    #[error("the ONNX model has no graph")]
    NoGraph,
    #[error("not a graph this exporter writes: {0}")]
    Layout(String),
}

/// The networks of an ONNX file written by [`min_ensemble_onnx`] (one member, or an ensemble's
/// `m0_`, `m1_` … branches), read back from its initializers, and the file's producer: `set`
/// says how a set network reads its rows (its `encoder_layers` are checked against the
/// file's). With them the file can be written anew by today's exporter, computing the same
/// function.
pub fn members_from_onnx(
    bytes: &[u8],
    set: Option<SetShape>,
) -> Result<(Vec<Mlp>, String), OnnxReadError> {
    let model = ModelProto::decode(bytes)?;
    let graph = model.graph.ok_or(OnnxReadError::NoGraph)?;
    let find = |name: &str| graph.initializer.iter().find(|t| t.name == name);
    let dense = |prefix: &str| -> Result<Vec<Dense>, OnnxReadError> {
        let mut layers = Vec::new();
        while let Some(w) = find(&format!("{prefix}W{}", layers.len())) {
            let k = layers.len();
            let b = find(&format!("{prefix}b{k}")).ok_or_else(|| {
                OnnxReadError::Layout(format!("{prefix}W{k} without {prefix}b{k}"))
            })?;
            let [rows, cols] = w.dims[..] else {
                return Err(OnnxReadError::Layout(format!(
                    "{prefix}W{k} is not a matrix"
                )));
            };
            let (rows, cols) = (rows as usize, cols as usize);
            if w.data_type != FLOAT
                || w.float_data.len() != rows * cols
                || b.float_data.len() != rows
                || layers.last().is_some_and(|l: &Dense| l.w.nrows() != cols)
            {
                return Err(OnnxReadError::Layout(format!(
                    "{prefix}W{k} / {prefix}b{k} do not fit the layers round them"
                )));
            }
            layers.push(Dense {
                // written row-major out × in (Gemm's transB = 1)
                w: DMatrix::from_row_slice(rows, cols, &w.float_data),
                b: DVector::from_column_slice(&b.float_data),
            });
        }
        Ok(layers)
    };
    let member = |prefix: &str| -> Result<Option<Mlp>, OnnxReadError> {
        let Some(s) = set else {
            let layers = dense(prefix)?;
            return Ok((!layers.is_empty()).then_some(Mlp { layers, set: None }));
        };
        let mut layers = dense(&format!("{prefix}enc_"))?;
        if layers.is_empty() {
            return Ok(None);
        }
        if layers.len() != s.encoder_layers {
            return Err(OnnxReadError::Layout(format!(
                "{} encoder layers, the card says {}",
                layers.len(),
                s.encoder_layers
            )));
        }
        layers.extend(dense(&format!("{prefix}trunk_"))?);
        Ok(Some(Mlp {
            layers,
            set: Some(s),
        }))
    };
    let members = match member("")? {
        Some(only) => vec![only],
        None => {
            let mut all = Vec::new();
            while let Some(m) = member(&format!("m{}_", all.len()))? {
                all.push(m);
            }
            all
        }
    };
    if members.is_empty() {
        return Err(OnnxReadError::Layout("no network's weights".into()));
    }
    Ok((members, model.producer_name))
}

/// An integer attribute of a node (`axis`, `keepdims`, `transB`).
fn int_attr(name: &str, i: i64) -> AttributeProto {
    AttributeProto {
        name: name.into(),
        i,
        r#type: ATTRIBUTE_INT,
        ..Default::default()
    }
}
