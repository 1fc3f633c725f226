//! The training config's schema in the OpenAPI document: typed from the default config, its
//! lists' fixed lengths, and bounded by this server's training caps.

use crate::learn::train::{TrainCaps, TrainConfig};

/// Marks the arrays the parser takes at one length only (the `[lo, hi]` ranges of the scene
/// generator) with that length as `minItems` and `maxItems`. Asked of the parser itself: the
/// default config with one such array a item longer or shorter does not deserialise.
fn fixed_lengths(
    schema: &mut utoipa::openapi::schema::Schema,
    value: &serde_json::Value,
    path: &mut Vec<String>,
) {
    use serde_json::Value;
    use utoipa::openapi::RefOr;
    use utoipa::openapi::schema::Schema;
    match (schema, value) {
        (Schema::Object(o), Value::Object(map)) => {
            for (k, v) in map {
                if let Some(RefOr::T(p)) = o.properties.get_mut(k) {
                    path.push(k.clone());
                    fixed_lengths(p, v, path);
                    path.pop();
                }
            }
        }
        (Schema::Array(a), Value::Array(items)) if !items.is_empty() => {
            let takes = |len: usize| {
                let mut config = serde_json::to_value(crate::learn::train::TrainConfig::default())
                    .expect("the default config serialises");
                let mut at = &mut config;
                for k in path.iter() {
                    at = &mut at[k.as_str()];
                }
                let mut changed = items.clone();
                changed.resize(len, items[items.len() - 1].clone());
                *at = Value::Array(changed);
                serde_json::from_value::<TrainConfig>(config).is_ok()
            };
            let n = items.len();
            if !takes(n + 1) && !takes(n - 1) {
                a.min_items = Some(n);
                a.max_items = Some(n);
            }
        }
        _ => {}
    }
}

/// Bounds a training request's schema by the caps `TrainCaps::check` applies: the largest
/// `steps`, `ensemble`, `max_episode_steps`, `dqn.buffer`, `dqn.batch`, hidden layers and units.
/// Where the CLI's default is over this server's cap, the field must be given (it is
/// `required`, and so is `dqn` for its fields), and its example becomes the cap. Returns
/// whether anything became required (then so is the request's `config`).
pub fn cap_schema(schema: &mut utoipa::openapi::schema::Schema, caps: &TrainCaps) -> bool {
    use utoipa::openapi::RefOr;
    use utoipa::openapi::schema::{ArrayItems, Schema};
    /// Caps a number; true when its default (the example) is over the cap.
    fn cap(s: &mut Schema, max: usize) -> bool {
        let mut over = false;
        if let Schema::Object(o) = s {
            // the cap, where it is below what any config may be
            let bound = match &o.maximum {
                Some(utoipa::Number::Int(n)) => *n as f64,
                Some(utoipa::Number::UInt(n)) => *n as f64,
                Some(utoipa::Number::Float(x)) => *x,
                None => f64::INFINITY,
            };
            if (max as f64) < bound {
                o.maximum = Some(utoipa::Number::UInt(max));
            }
            for e in &mut o.examples {
                if e.as_u64().is_some_and(|v| v > max as u64) {
                    *e = serde_json::json!(max);
                    over = true;
                }
            }
        }
        over
    }
    fn prop<'a>(s: &'a mut Schema, name: &str) -> Option<&'a mut Schema> {
        match s {
            Schema::Object(o) => match o.properties.get_mut(name) {
                Some(RefOr::T(p)) => Some(p),
                _ => None,
            },
            _ => None,
        }
    }
    fn require(s: &mut Schema, name: &str) {
        if let Schema::Object(o) = s
            && !o.required.iter().any(|r| r == name)
        {
            o.required.push(name.to_string());
        }
    }
    let mut required = false;
    for (name, max) in [
        ("steps", caps.max_steps),
        ("ensemble", caps.max_ensemble),
        ("max_episode_steps", caps.max_episode_steps),
    ] {
        if let Some(p) = prop(schema, name)
            && cap(p, max)
        {
            require(schema, name);
            required = true;
        }
    }
    let mut dqn_required = false;
    if let Some(dqn) = prop(schema, "dqn") {
        for (name, max) in [("buffer", caps.max_buffer), ("batch", caps.max_batch)] {
            if let Some(p) = prop(dqn, name)
                && cap(p, max)
            {
                require(dqn, name);
                dqn_required = true;
            }
        }
        // the trunk's widths and the set encoder's, capped alike
        for list_name in ["hidden", "encoder"] {
            let Some(Schema::Array(a)) = prop(dqn, list_name) else {
                continue;
            };
            a.max_items = Some(caps.max_layers);
            let mut over = false;
            if let ArrayItems::RefOrSchema(item) = &mut a.items
                && let RefOr::T(item) = item.as_mut()
            {
                over |= cap(item, caps.max_hidden_units);
            }
            for e in &mut a.examples {
                if let Some(list) = e.as_array_mut() {
                    over |= list.len() > caps.max_layers
                        || list
                            .iter()
                            .any(|h| h.as_u64().is_some_and(|h| h > caps.max_hidden_units as u64));
                    list.truncate(caps.max_layers);
                    for h in list.iter_mut() {
                        if h.as_u64().is_some_and(|h| h > caps.max_hidden_units as u64) {
                            *h = serde_json::json!(caps.max_hidden_units);
                        }
                    }
                }
            }
            if over {
                require(dqn, list_name);
                dqn_required = true;
            }
        }
    }
    if dqn_required {
        require(schema, "dqn");
    }
    required || dqn_required
}

/// The training config's schema, typed from the default config: every field, its type and its
/// default (as the example). Fields given override the defaults; unknown fields are a 422.
/// `overrides`: the request's form, without `scenarios` (a request names its scenarios in
/// `scenario`, and `config.scenarios` is refused).
pub fn config_schema(overrides: bool) -> utoipa::openapi::schema::Schema {
    use utoipa::openapi::schema::Schema;
    let default = serde_json::to_value(crate::learn::train::TrainConfig::default())
        .expect("the default config serialises");
    let mut schema = super::schema::schema_of_value(&default);
    fixed_lengths(&mut schema, &default, &mut Vec::new());
    // the ranges and non-empty lists `validate` checks, from the same table
    crate::range::document_paths(&mut schema, &crate::learn::config::bounds());
    for path in crate::learn::config::non_empty() {
        match crate::range::schema_at(&mut schema, &path) {
            Some(Schema::Array(a)) => a.min_items = Some(1),
            _ => panic!("the config schema has no list at {path}"),
        }
    }
    if overrides && let Schema::Object(o) = &mut schema {
        o.properties.shift_remove("scenarios");
    }
    // what each part is (TrainConfig's own doc comments); the leaves say their defaults
    const PARTS: &[(&str, &str)] = &[
        ("id", "Id of the model to write."),
        ("description", "The model card's description."),
        (
            "seed",
            "Seed of the run; the same config and seed give the same model bytes.",
        ),
        (
            "features",
            "The feature layout the networks read: people-ego, people-ego-v2, people-ego-v3, people-ego-v4, people-cell (one row per cell, every heading's Q-values out) or people-set (a block per person, read by a set encoder of dqn.encoder's widths); queue-ego, which reads the zone, is an ablation for the CLI only.",
        ),
        (
            "ensemble",
            "Networks trained, member k with seed seed + k; the exported Q_s is their elementwise minimum.",
        ),
        (
            "scenarios",
            "The scenarios trained on: each episode draws one of them for its scene, and the reward's virtual obstacle is the union of their zones.",
        ),
        ("steps", "Environment steps of each member."),
        (
            "max_episode_steps",
            "Step limit of one episode (a truncation, which bootstraps).",
        ),
        (
            "rewards",
            "The reward: k_g for reaching the goal, k_r per step, k_s per step into a zone.",
        ),
        (
            "scenes",
            "The training scene generator: resolutions, sizes, queue lengths, spacing, walls, bystanders, starts.",
        ),
        (
            "dqn",
            "The DQN: hidden widths (and a set encoder's), learning rate, discount, batch, buffer, exploration, target updates, Polyak averaging.",
        ),
        (
            "card",
            "Defaults written into the model card: w, k_thresh, horizon_m.",
        ),
    ];
    if let Schema::Object(o) = &mut schema {
        for (name, what) in PARTS {
            if let Some(utoipa::openapi::RefOr::T(p)) = o.properties.get_mut(*name) {
                match p {
                    Schema::Object(x) => {
                        let default = x.description.take().unwrap_or_default();
                        x.description = Some(format!("{what} {default}").trim().to_string());
                    }
                    Schema::Array(x) => {
                        let default = x.description.take().unwrap_or_default();
                        x.description = Some(format!("{what} {default}").trim().to_string());
                    }
                    _ => {}
                }
            }
        }
        o.description = Some(
            "Overrides of the training config (the fields of models/*.toml; each example is its default). features: people-ego, people-ego-v2, people-ego-v3, people-ego-v4, people-cell or people-set over HTTP (v4 by default for any scenario but the queue). Unknown fields are a 422. Without id, the model is named <scenario>-<16 random hex digits> (not the job id, which only its owner knows).".into(),
        );
        o.examples = vec![serde_json::json!({"steps": 20000, "dqn": {"hidden": [64, 64]}})];
    }
    schema
}
