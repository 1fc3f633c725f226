//! The model card: what a model is, what it expects, and how it was trained and evaluated.

use std::path::Path;

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::ModelError;
use crate::features::Layout;
use crate::lattice::ACTION_NAMES;
use crate::scenario;

/// The feature layout a model was trained on.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[schema(example = json!({"layout": "people-ego", "version": 1, "dim": 128, "slots": 8}))]
pub struct FeatureSpec {
    /// Layout name: `people-ego` (what a robot sees, one row per state), `people-cell` (the same,
    /// one row per cell with every heading's Q-values), `people-set` (one row per state, a block
    /// per person for a set encoder), or `queue-ego` (the zone-reading ablation).
    #[schema(example = "people-ego")]
    pub layout: String,
    /// Layout version; must match this build's.
    #[schema(example = 1)]
    pub version: u32,
    /// Values per row, D (the ONNX input's second dimension).
    #[schema(example = 128)]
    pub dim: usize,
    /// Person slots, K.
    #[schema(example = 8)]
    pub slots: usize,
}

impl FeatureSpec {
    /// The spec of a layout of this build.
    pub fn of(layout: Layout) -> FeatureSpec {
        let l = layout.spec();
        FeatureSpec {
            layout: l.name.into(),
            version: l.version,
            dim: l.dim,
            slots: l.slots,
        }
    }
}

/// A model card (`models/<id>.json`), stored next to its ONNX file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct ModelCard {
    /// Model id, used in `model` of a plan request and in `/v1/models/{id}`.
    #[schema(example = "queue-v8")]
    pub id: String,
    /// The social scenario the model was trained for, or several joined by `+` (a model trained
    /// on a mixture of them, e.g. `queue+groups+walkers`): the layers it prices.
    #[schema(example = "queue")]
    pub scenario: String,
    /// Free text for people.
    #[serde(default)]
    #[schema(example = "Q_s of a DQN trained on random queues")]
    pub description: String,
    /// ONNX file name, relative to the card.
    #[schema(example = "queue-v8.onnx")]
    pub onnx: String,
    /// SHA-256 of the ONNX file, hex; a file that does not match is refused.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(example = "9f2c…")]
    pub onnx_sha256: Option<String>,
    /// Feature layout of the input.
    pub features: FeatureSpec,
    /// Action order of the output columns.
    #[schema(example = json!(["forward", "backward", "turn_left", "turn_right"]))]
    pub actions: Vec<String>,
    /// Social penalty per zone step used in training; Q̂_s = clamp(1 + Q_s/k_s, 0, 1).
    #[schema(example = 1.0)]
    pub k_s: f64,
    /// Default weight of the social objective.
    #[schema(example = 10.0)]
    pub w: f64,
    /// Default confidence threshold of the social heuristic.
    #[schema(example = 0.5)]
    pub k_thresh: f64,
    /// The learned cost's noise floor: the planner prices max(0, c − c_floor)/(1 − c_floor)
    /// of the network's c_s. 0 (the default, for cards written before it) keeps c_s as it is.
    #[serde(default)]
    #[schema(example = 0.03)]
    pub c_floor: f64,
    /// Discount factor used in training.
    #[schema(example = 0.97)]
    pub gamma: f64,
    /// Q_s is evaluated only on states within this distance (m) of a person (a walker: of where
    /// they will be in the next 3 s) or of the goal when somebody is within twice this of it;
    /// c_s is 0 farther away, and 0 everywhere in a scene with nobody in it (the zone-reading
    /// ablation: within this of its zone's box).
    #[schema(example = 4.0)]
    pub horizon_m: f64,
    /// How the model was trained (config, seed, wall time, steps, learning curve).
    #[serde(default)]
    #[schema(schema_with = training_schema)]
    pub training: serde_json::Value,
    /// Evaluation figures.
    #[serde(default)]
    #[schema(schema_with = evaluation_schema)]
    pub evaluation: serde_json::Value,
}

/// Whether `id` may name a model: non-empty `[A-Za-z0-9._-]` (it is a file name and a path
/// segment of `/v1/models/{id}`).
pub fn is_model_id(id: &str) -> bool {
    !id.is_empty()
        && id
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c))
}

impl ModelCard {
    /// Reads a card's training record under today's key names: the record is the config as it
    /// was written, and a key renamed since (`scenes.facing_head_prob` →
    /// `scenes.facing_goal_prob`) is moved to its new name, so every card served matches the
    /// schema of `TrainConfig`.
    pub fn upgrade(&mut self) {
        if let Some(scenes) = self
            .training
            .pointer_mut("/config/scenes")
            .and_then(|v| v.as_object_mut())
            && let Some(v) = scenes.remove("facing_head_prob")
        {
            scenes.entry("facing_goal_prob").or_insert(v);
        }
    }

    /// The card's feature layout (valid cards only name known ones).
    pub fn layout(&self) -> Layout {
        Layout::find(&self.features.layout, self.features.version).unwrap_or_default()
    }

    /// The scenarios the model prices.
    pub fn scenarios(&self) -> Vec<&str> {
        self.scenario.split('+').collect()
    }

    /// Checks the card against this build's scenario, feature layout and action order.
    pub fn validate(&self, file: &str) -> Result<(), ModelError> {
        let bad = |message: String| ModelError::Card {
            file: file.to_string(),
            message,
        };
        if !is_model_id(&self.id) {
            return Err(bad(format!(
                "id {:?} must be non-empty [A-Za-z0-9._-]",
                self.id
            )));
        }
        if self.id == "default" {
            return Err(bad(
                "id \"default\" is reserved (it names the default model in the API)".into(),
            ));
        }
        if self.onnx.contains('/') || self.onnx.contains('\\') || self.onnx.starts_with('.') {
            return Err(bad(format!(
                "onnx {:?} must be a plain file name",
                self.onnx
            )));
        }
        for name in self.scenarios() {
            scenario::by_name(name).ok_or_else(|| {
                bad(format!(
                    "unknown scenario {name:?} (this build has {})",
                    scenario::names().join(", ")
                ))
            })?;
        }
        let f = &self.features;
        if !Layout::known_name(&f.layout) {
            return Err(bad(format!(
                "unknown feature layout {:?} (this build computes {} v1 to v4, {} v1, and the ablation {})",
                f.layout,
                Layout::PeopleEgo.spec().name,
                Layout::PeopleCell.spec().name,
                Layout::QueueZone.spec().name
            )));
        }
        let Some(layout) = Layout::find(&f.layout, f.version) else {
            return Err(bad(format!(
                "feature layout {} v{} is not one this build computes",
                f.layout, f.version
            )));
        };
        let l = layout.spec();
        if f.dim != l.dim || f.slots != l.slots {
            return Err(bad(format!(
                "feature layout {} v{} (D={}, K={}) does not match this build's {} v{} (D={}, K={})",
                f.layout, f.version, f.dim, f.slots, l.name, l.version, l.dim, l.slots
            )));
        }
        if self.actions != ACTION_NAMES {
            return Err(bad(format!(
                "actions {:?} must be {:?}",
                self.actions, ACTION_NAMES
            )));
        }
        let num = |name: &str, v: f64, ok: bool| {
            if v.is_finite() && ok {
                Ok(())
            } else {
                Err(bad(format!("{name} = {v} is out of range")))
            }
        };
        num("k_s", self.k_s, self.k_s > 0.0)?;
        num("w", self.w, self.w >= 0.0)?;
        num(
            "k_thresh",
            self.k_thresh,
            (0.0..=1.0).contains(&self.k_thresh),
        )?;
        num("c_floor", self.c_floor, (0.0..=0.9).contains(&self.c_floor))?;
        num("gamma", self.gamma, (0.0..1.0).contains(&self.gamma))?;
        num("horizon_m", self.horizon_m, self.horizon_m > 0.0)?;
        Ok(())
    }
}

fn number(description: &str, example: serde_json::Value) -> utoipa::openapi::schema::Schema {
    use utoipa::openapi::schema::{ObjectBuilder, Schema, Type};
    let t = if example.is_f64() {
        Type::Number
    } else {
        Type::Integer
    };
    Schema::Object(
        ObjectBuilder::new()
            .schema_type(t)
            .description(Some(description))
            .examples([example])
            .build(),
    )
}

/// The training record a trainer writes (`hplsv train` and `POST /v1/train`). Other keys are
/// allowed: cards from other trainers (and test cards) record what they did their own way.
fn training_schema() -> utoipa::openapi::schema::Schema {
    use serde_json::json;
    use utoipa::openapi::schema::{
        AdditionalProperties, ArrayBuilder, ObjectBuilder, Ref, Schema, Type,
    };
    let ensemble = ObjectBuilder::new()
        .schema_type(Type::Object)
        .description(Some(
            "The ensemble exported: its members, their seeds, and how they are combined.",
        ))
        .property("members", number("Networks trained.", json!(1)))
        .property(
            "seeds",
            ArrayBuilder::new()
                .description(Some("Each member's seed."))
                .items(utoipa::openapi::RefOr::T(number("A seed.", json!(1))))
                .examples([json!([1])]),
        )
        .property(
            "export",
            ObjectBuilder::new()
                .schema_type(Type::String)
                .description(Some("How the members' Q_s are combined."))
                .examples([json!("elementwise minimum of the members' Q_s")]),
        )
        .additional_properties(Some(AdditionalProperties::FreeForm(true)));
    Schema::Object(
        ObjectBuilder::new()
            .schema_type(Type::Object)
            .description(Some("How the model was trained: the algorithm, the whole config, the seed, the ensemble, steps, wall time and the learning curve. Cards from other trainers may record other keys."))
            .property(
                "algorithm",
                ObjectBuilder::new()
                    .schema_type(Type::String)
                    .description(Some("The learning algorithm."))
                    .examples([json!("DQN (double-DQN targets); Q_s learned on r_s with Q_T's greedy bootstrap")]),
            )
            .property("config", Ref::from_schema_name("TrainConfig"))
            .property("seed", number("The run's seed.", json!(1)))
            .property("ensemble", ensemble)
            .property("steps", number("Environment steps taken.", json!(1200000)))
            .property("episodes", number("Episodes run.", json!(21000)))
            .property("updates", number("Gradient updates.", json!(300000)))
            .property("wall_time_s", number("Wall time, seconds.", json!(950.5)))
            .property("env_steps_per_s", number("Environment steps per second.", json!(1263.0)))
            .property("updates_per_s", number("Gradient updates per second.", json!(316.0)))
            .property(
                "learning_curve",
                ArrayBuilder::new()
                    .description(Some("The learning curve, thinned."))
                    .items(Ref::from_schema_name("CurvePoint"))
                    .examples([json!([{"step": 5000, "episodes": 80, "mean_return": 3.2, "social_penalty": 0.4}])]),
            )
            .additional_properties(Some(AdditionalProperties::FreeForm(true)))
            .examples([json!({"algorithm": "DQN (double-DQN targets); Q_s learned on r_s with Q_T's greedy bootstrap", "seed": 1, "steps": 1200000, "episodes": 21000, "wall_time_s": 950.5})])
            .build(),
    )
}

/// The evaluation a trainer records: the command and the table's rows (`hplsv eval`'s).
fn evaluation_schema() -> utoipa::openapi::schema::Schema {
    use serde_json::json;
    use utoipa::openapi::schema::{
        AdditionalProperties, ArrayBuilder, ObjectBuilder, Ref, Schema, Type,
    };
    Schema::Object(
        ObjectBuilder::new()
            .schema_type(Type::Object)
            .description(Some("The evaluation recorded when the model was made: the command that gives it and its table, a row per planner and set. Empty for models that were not evaluated."))
            .property(
                "command",
                ObjectBuilder::new()
                    .schema_type(Type::String)
                    .description(Some("What was run (seed and cases per set)."))
                    .examples([json!("hplsv eval (seed 7, 40 cases per set)")]),
            )
            .property(
                "rows",
                ArrayBuilder::new()
                    .description(Some("A row per planner and set."))
                    .items(Ref::from_schema_name("EvalRow"))
                    .examples([json!([{"set": "demo 30×30", "planner": "hplsv", "cases": 40, "found_pct": 100.0, "cut_pct": 0.0, "length_vs_oracle": 1.01, "missed_vs_oracle": 0, "length_vs_astar": 1.15, "expanded_vs_oracle": 1.9, "mean_expanded": 220.0, "mean_ms": 0.4}])]),
            )
            .additional_properties(Some(AdditionalProperties::FreeForm(true)))
            .examples([json!({"command": "hplsv eval (seed 7, 40 cases per set)", "rows": [{"set": "demo 30×30", "planner": "hplsv", "cases": 40, "found_pct": 100.0, "cut_pct": 0.0, "length_vs_oracle": 1.01, "missed_vs_oracle": 0, "length_vs_astar": 1.15, "expanded_vs_oracle": 1.9, "mean_expanded": 220.0, "mean_ms": 0.4}]})])
            .build(),
    )
}

/// Writes `<id>.onnx` and `<id>.json` into `dir` atomically: each goes to a temporary file that
/// is renamed into place, the card last, so a reader sees either no model or a whole one.
pub fn write_model(dir: &Path, card: &ModelCard, onnx: &[u8]) -> std::io::Result<()> {
    let mut card = card.clone();
    card.onnx_sha256 = Some(super::sha256_hex(onnx));
    std::fs::create_dir_all(dir)?;
    put_file(dir, &card.onnx, onnx)?;
    let mut text = serde_json::to_vec_pretty(&card).expect("a card serialises");
    text.push(b'\n');
    put_file(dir, &format!("{}.json", card.id), &text)
}

/// Removes the temporary files (`.NAME.tmp-PID`) in `dir` whose writing process is gone: what
/// a crash between a write and its rename left. Called as a server opens its models
/// directory; a file whose writer is alive (another server sharing the directory, in this
/// PID namespace) is left to it.
pub fn collect_stale_temporaries(dir: &Path) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    for e in rd.flatten() {
        let name = e.file_name();
        let name = name.to_string_lossy();
        let Some(pid) = name
            .strip_prefix('.')
            .and_then(|n| n.rsplit_once(".tmp-"))
            .and_then(|(_, tail)| tail.split('-').next()?.parse::<i32>().ok())
        else {
            continue;
        };
        if pid as u32 != std::process::id() && !process_alive(pid) {
            match std::fs::remove_file(e.path()) {
                Ok(()) => {
                    tracing::info!(file = %name, "removed a temporary file its dead writer left")
                }
                Err(err) => {
                    tracing::warn!(file = %name, error = %err, "cannot remove a stale temporary file")
                }
            }
        }
    }
}

/// Whether a process of this id runs (in this PID namespace).
fn process_alive(pid: i32) -> bool {
    if pid <= 0 {
        return true;
    }
    #[cfg(unix)]
    {
        // SAFETY: signal 0 only checks that the process exists and may be signalled
        let r = unsafe { libc::kill(pid, 0) };
        r == 0 || std::io::Error::last_os_error().raw_os_error() != Some(libc::ESRCH)
    }
    #[cfg(not(unix))]
    {
        true
    }
}

/// Writes `bytes` as `dir/name` atomically: a temporary file, synced, renamed into place.
pub(crate) fn put_file(dir: &Path, name: &str, bytes: &[u8]) -> std::io::Result<()> {
    let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
    std::fs::write(&tmp, bytes)?;
    std::fs::File::open(&tmp)?.sync_all()?;
    std::fs::rename(&tmp, dir.join(name))
}

#[cfg(test)]
mod upgrade_tests {
    use super::ModelCard;

    #[test]
    fn a_card_written_before_the_rename_is_read_with_the_new_key() {
        let mut card: ModelCard = serde_json::from_value(serde_json::json!({
            "id": "old", "scenario": "queue", "description": "d", "onnx": "old.onnx",
            "features": {"layout": "people-ego", "version": 1, "dim": 140, "slots": 8},
            "actions": ["forward", "backward", "turn_left", "turn_right"],
            "k_s": 1.0, "w": 3.0, "k_thresh": 0.5, "gamma": 0.2, "horizon_m": 2.0,
            "training": {"config": {"scenes": {"facing_head_prob": 0.4, "wall_prob": 0.15}}},
            "evaluation": {}
        }))
        .unwrap();
        card.upgrade();
        let scenes = &card.training["config"]["scenes"];
        assert_eq!(scenes["facing_goal_prob"], 0.4);
        assert!(scenes.get("facing_head_prob").is_none());
        assert_eq!(scenes["wall_prob"], 0.15);
        // a card without the record is left alone
        card.training = serde_json::json!({"kind": "none"});
        card.upgrade();
        assert_eq!(card.training, serde_json::json!({"kind": "none"}));
    }
}
