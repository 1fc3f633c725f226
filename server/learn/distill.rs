//! Distillation: a smaller network (the student) trained to give a trained model's Q_s (the
//! teacher's) on the states the planner asks about, drawn from the teacher's own training
//! scenes — the same costs from cheaper rows.
//!
//! A learned plan's time is mostly its rows (features and inference, ~2 µs each against ~0.1 µs
//! per expansion), and the defaults are two-member ensembles of 128×128 networks: 69,632
//! multiply-adds a row for a 140-wide input. A single 64×64 student is about a fifth of that.
//! The student reads the teacher's feature layout, so every guard on the features (they are
//! written from the goal and the people alone) holds for it unchanged.

use std::time::Instant;

use nalgebra::DMatrix;
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng, rngs::StdRng};
use serde::{Deserialize, Serialize};

use super::config::{ConfigError, TrainConfig};
use super::sampler::SceneSampler;
use crate::features::Layout;
use crate::grid::CellRect;
use crate::lattice::{ACTIONS, HEADINGS};
use crate::model::{ModelCard, QsModel};
use crate::nn::{Adam, Mlp};
use crate::social::tiles::{Reach, cost_from_q};

/// A distillation run (TOML; every field but `id` and `teacher` has a default).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(remote = "Self", deny_unknown_fields, default)]
pub struct DistillConfig {
    /// Id of the student model to write.
    pub id: String,
    pub description: String,
    /// The teacher: the id of a model in the models directory.
    pub teacher: String,
    /// The teacher's training config, whose scenes the states are drawn from. Default:
    /// `<models dir>/<teacher>.toml`.
    pub teacher_config: Option<String>,
    pub seed: u64,
    /// The student's feature layout: the teacher's (the default), or `people-cell` for a student
    /// that takes one row per cell and gives all 8 headings' Q-values (the teacher's rows of
    /// the cell's 8 headings are its targets).
    pub features: Option<Layout>,
    /// The student's hidden layer widths.
    pub hidden: Vec<usize>,
    /// Rows (cell × heading) drawn in all; 5 % of the scenes are held out for validation.
    pub rows: usize,
    /// Cells drawn per scene, each with its 8 headings' rows.
    pub cells_per_scene: usize,
    pub epochs: usize,
    pub batch: usize,
    pub lr: f32,
}

crate::strict::objects_only!(DistillConfig, "a distillation configuration", serialize);

impl Default for DistillConfig {
    fn default() -> Self {
        DistillConfig {
            id: String::new(),
            description: String::new(),
            teacher: String::new(),
            teacher_config: None,
            features: None,
            seed: 1,
            hidden: vec![64, 64],
            rows: 400_000,
            cells_per_scene: 64,
            epochs: 30,
            batch: 512,
            lr: 1e-3,
        }
    }
}

impl DistillConfig {
    pub fn from_toml(text: &str) -> Result<DistillConfig, String> {
        toml::from_str(text).map_err(|e| e.to_string().replace('\n', " "))
    }

    /// Checks ranges, so that a bad config fails before any work.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let bad = |field: &str, message: &str| {
            Err(ConfigError {
                field: field.into(),
                message: message.into(),
            })
        };
        let id_ok = crate::model::card::is_model_id;
        if !id_ok(&self.id) {
            return bad("id", "must be non-empty [A-Za-z0-9._-]");
        }
        if !id_ok(&self.teacher) {
            return bad("teacher", "must be a model id, non-empty [A-Za-z0-9._-]");
        }
        if self.teacher == self.id {
            return bad("id", "must differ from the teacher's");
        }
        if self.features.is_some_and(|l| l.reads_zone()) {
            return bad(
                "features",
                "a student reads what a robot sees: people-cell, or the teacher's own layout",
            );
        }
        if self.hidden.is_empty() || self.hidden.len() > 4 {
            return bad("hidden", "must hold 1 to 4 layer widths");
        }
        if self.hidden.iter().any(|&w| !(1..=1024).contains(&w)) {
            return bad("hidden", "every width must be in [1, 1024]");
        }
        if !(1_000..=20_000_000).contains(&self.rows) {
            return bad("rows", "must be in [1000, 20000000]");
        }
        if !(1..=4096).contains(&self.cells_per_scene) {
            return bad("cells_per_scene", "must be in [1, 4096]");
        }
        if !(1..=1000).contains(&self.epochs) {
            return bad("epochs", "must be in [1, 1000]");
        }
        if !(1..=65_536).contains(&self.batch) {
            return bad("batch", "must be in [1, 65536]");
        }
        if !(self.lr > 0.0 && self.lr <= 1.0) {
            return bad("lr", "must be in (0, 1]");
        }
        if self.description.len() > 4096 {
            return bad("description", "must be at most 4096 bytes");
        }
        Ok(())
    }
}

/// How close a network's costs are to the teacher's on held-out rows.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Fit {
    /// Mean squared error of Q_s (clamped to [−k_s, 0], the range c_s reads).
    pub q_mse: f64,
    /// Mean |c_s − c_s(teacher)| over every (row, action).
    pub cost_mae: f64,
    /// Where the teacher's c_s > 0.1: the mean |c_s − c_s(teacher)| there.
    pub cost_mae_where_costly: f64,
    /// The share of (row, action) whose c_s is off by more than 0.1.
    pub off_by_over_0_1: f64,
}

/// A finished distillation: the student (taking raw features) and what it measured.
pub struct Distilled {
    pub student: Mlp,
    /// What the student reads.
    pub layout: Layout,
    pub rows_train: usize,
    pub rows_held_out: usize,
    pub scenes: usize,
    /// The student before training and after, on the held-out rows.
    pub before: Fit,
    pub after: Fit,
    pub wall_s: f64,
}

/// The rows the planner would hand `layout`'s network in the teacher's training scenes: cells
/// drawn in each scene's [`Reach`] (where the planner prices), off obstacles, each with its 8
/// headings' rows, written by the planner's own feature code. Returns the rows and the scene
/// each cell came from.
pub fn draw_rows(
    cfg: &DistillConfig,
    teacher_cfg: &TrainConfig,
    layout: Layout,
    horizon_m: f64,
) -> Result<(Vec<f32>, Vec<usize>), String> {
    let d = draw(cfg, teacher_cfg, layout, horizon_m, false)?;
    Ok((d.obs, d.scene_of))
}

/// What [`draw`] drew: the teacher's rows (8 a cell), the scene of each cell and, for a cell
/// student, each cell's `people-cell` row and its frame's quarter turn.
struct Drawn {
    obs: Vec<f32>,
    scene_of: Vec<usize>,
    cell_rows: Vec<f32>,
    quarters: Vec<usize>,
}

fn draw(
    cfg: &DistillConfig,
    teacher_cfg: &TrainConfig,
    layout: Layout,
    horizon_m: f64,
    cells_too: bool,
) -> Result<Drawn, String> {
    let version = layout
        .people_ego()
        .ok_or("only a people-ego model can be distilled (the ablation reads the zone)")?;
    let dim = layout.spec().dim;
    let cell_dim = crate::features::LAYOUT_CELL.dim;
    let mut sampler =
        SceneSampler::for_scenarios(teacher_cfg.scenes.clone(), &teacher_cfg.scenario_names());
    let mut rng = StdRng::seed_from_u64(cfg.seed);
    let cells_wanted = cfg.rows.div_ceil(HEADINGS);
    let mut d = Drawn {
        obs: Vec::with_capacity(cells_wanted * HEADINGS * dim),
        scene_of: Vec::with_capacity(cells_wanted),
        cell_rows: Vec::with_capacity(if cells_too {
            cells_wanted * cell_dim
        } else {
            0
        }),
        quarters: Vec::new(),
    };
    let mut row = vec![0.0f32; HEADINGS * dim];
    let mut cell_row = vec![0.0f32; cell_dim];
    let mut scene = 0;
    // scenes with nobody in them (or no cell of their reach on the map) yield no row: bound
    // the draws all the same
    let mut empty_scenes = 0;
    while d.scene_of.len() < cells_wanted {
        let (env, _) = sampler.sample(&mut rng);
        let geo = env.grid.geometry;
        let people = &env.judged.scene.people;
        let region = Reach::of(version, env.goal, people, horizon_m)
            .map(|reach| {
                let (lo, hi) = reach.bounds();
                (CellRect::covering(&geo, lo, hi, 0), reach)
            })
            .filter(|(region, _)| region.cells() > 0);
        let Some((region, reach)) = region else {
            empty_scenes += 1;
            if empty_scenes > 10_000 {
                return Err("the teacher's scenes hold nobody to distil on".into());
            }
            continue;
        };
        let mut got = 0;
        for _ in 0..cfg.cells_per_scene * 4 {
            if got == cfg.cells_per_scene || d.scene_of.len() == cells_wanted {
                break;
            }
            let i = region.i0 + rng.random_range(0..region.w);
            let j = region.j0 + rng.random_range(0..region.h);
            let pos = geo.center(i, j);
            if env.grid.is_blocked(geo.index(i, j)) || !reach.near(pos) {
                continue;
            }
            env.people
                .write_cell(version, pos, geo.resolution, &mut row);
            d.obs.extend_from_slice(&row);
            if cells_too {
                env.people
                    .write_cell_row(pos, geo.resolution, &mut cell_row);
                d.cell_rows.extend_from_slice(&cell_row);
                d.quarters.push(env.people.quarter());
            }
            d.scene_of.push(scene);
            got += 1;
        }
        scene += 1;
    }
    Ok(d)
}

/// Trains a student of `cfg.hidden` on the teacher's Q_s over [`draw_rows`]' rows (for a
/// `people-cell` student, on its cell rows of the same cells, with the teacher's 8 headings'
/// values as its 32 targets in the cell frame's heading order). `progress` hears each epoch's
/// held-out fit.
pub fn distill(
    cfg: &DistillConfig,
    teacher: &dyn QsModel,
    teacher_card: &ModelCard,
    teacher_cfg: &TrainConfig,
    progress: &mut dyn FnMut(usize, &Fit),
) -> Result<Distilled, String> {
    let t0 = Instant::now();
    let layout = teacher_card.layout();
    let dim = teacher_card.features.dim;
    if layout.spec().dim != dim {
        return Err(format!(
            "the teacher's card says {dim} features, its layout has {}",
            layout.spec().dim
        ));
    }
    let student_layout = cfg.features.unwrap_or(layout);
    let per_cell = student_layout.per_cell();
    if student_layout != layout && !(per_cell && layout.people_ego().is_some()) {
        return Err(format!(
            "a {} student cannot learn from a {} teacher: the student reads the teacher's layout, or {} from a people-ego teacher",
            student_layout.spec().name,
            layout.spec().name,
            crate::features::CELL_NAME
        ));
    }
    if layout.spec().outputs != ACTIONS {
        return Err("the teacher must give one state's 4 Q-values a row".into());
    }
    let drawn = draw(cfg, teacher_cfg, layout, teacher_card.horizon_m, per_cell)?;
    let cells = drawn.scene_of.len();
    let k_s = teacher_card.k_s as f32;
    // the teacher's Q_s, clamped to what c_s reads: below −k_s every value is c_s = 1; a
    // cell's 8 rows give its 32 values, world heading by heading
    let mut target = Vec::with_capacity(cells * HEADINGS * ACTIONS);
    for chunk in drawn.obs.chunks(4096 * dim) {
        let q = teacher
            .q_values(chunk, chunk.len() / dim)
            .map_err(|e| e.to_string())?;
        target.extend(q.into_iter().map(|v| v.clamp(-k_s, 0.0)));
    }
    // (student rows, their width, Q-values a row)
    let (obs, sdim, outs) = if per_cell {
        // the cell student's outputs come in its frame's heading order
        const PER_CELL: usize = HEADINGS * ACTIONS;
        let mut framed = vec![0.0f32; target.len()];
        for (c, &quarter) in drawn.quarters.iter().enumerate() {
            for j in 0..HEADINGS {
                let h = crate::features::world_heading(j, quarter);
                framed[c * PER_CELL + j * ACTIONS..c * PER_CELL + (j + 1) * ACTIONS]
                    .copy_from_slice(
                        &target[c * PER_CELL + h * ACTIONS..c * PER_CELL + (h + 1) * ACTIONS],
                    );
            }
        }
        target = framed;
        (drawn.cell_rows, student_layout.spec().dim, PER_CELL)
    } else {
        (drawn.obs, dim, ACTIONS)
    };
    let rows = obs.len() / sdim;
    let rows_a_cell = rows / cells.max(1);
    // the last 5 % of scenes are held out, so validation rows come from scenes never trained on
    let scenes = drawn.scene_of.last().map_or(0, |s| s + 1);
    let first_held = (scenes as f64 * 0.95).floor() as usize;
    let split = drawn.scene_of.partition_point(|&s| s < first_held) * rows_a_cell;
    if split == 0 || split == rows {
        return Err(format!(
            "{rows} rows from {scenes} scenes are too few to hold some out; raise rows"
        ));
    }
    let scale = super::train::feature_scale(student_layout);
    let scaled: Vec<f32> = obs
        .chunks_exact(sdim)
        .flat_map(|r| r.iter().zip(&scale).map(|(x, s)| x * s))
        .collect();
    drop(obs);
    let mut widths = vec![sdim];
    widths.extend(&cfg.hidden);
    widths.push(outs);
    let mut net = Mlp::seeded(&widths, cfg.seed);
    let mut opt = Adam::new(&net, cfg.lr, Some(10.0));
    let held = (split..rows).collect::<Vec<_>>();
    let fit = |net: &Mlp| held_out_fit(net, &scaled, &target, (sdim, outs), &held, k_s);
    let before = fit(&net);
    let mut order: Vec<usize> = (0..split).collect();
    let mut rng = StdRng::seed_from_u64(cfg.seed ^ 0xd157);
    let mut after = before;
    for epoch in 0..cfg.epochs {
        // the rate falls linearly to a twentieth: late epochs refine rather than jump about
        // (at a constant rate the held-out error wandered by a tenth between epochs)
        let f = epoch as f32 / cfg.epochs.max(2).saturating_sub(1) as f32;
        opt.lr = cfg.lr * (1.0 - 0.95 * f);
        order.shuffle(&mut rng);
        for batch in order.chunks(cfg.batch) {
            let b = batch.len();
            let x = DMatrix::from_fn(sdim, b, |r, c| scaled[batch[c] * sdim + r]);
            let y = DMatrix::from_fn(outs, b, |r, c| target[batch[c] * outs + r]);
            let (out, cache) = net.forward_train(x);
            // the mean over (row, action) pairs, whatever the outputs a row: a cell row's 32
            // values weigh what 8 state rows' do
            let grads = net.backward(
                &cache,
                (out - y) * (2.0 * ACTIONS as f32 / (b * outs) as f32),
            );
            opt.step(&mut net, &grads);
        }
        after = fit(&net);
        progress(epoch + 1, &after);
    }
    Ok(Distilled {
        student: net.fold_input_scale(&scale),
        layout: student_layout,
        rows_train: split,
        rows_held_out: rows - split,
        scenes,
        before,
        after,
        wall_s: t0.elapsed().as_secs_f64(),
    })
}

/// The fit of `net` (on scaled rows of `dims.0` values, `dims.1` Q-values each) to the
/// targets of the rows `held`.
fn held_out_fit(
    net: &Mlp,
    scaled: &[f32],
    target: &[f32],
    dims: (usize, usize),
    held: &[usize],
    k_s: f32,
) -> Fit {
    let (dim, outs) = dims;
    let (mut se, mut ae, mut n, mut costly_ae, mut costly, mut off) = (0.0, 0.0, 0, 0.0, 0, 0);
    for chunk in held.chunks(4096) {
        let x: Vec<f32> = chunk
            .iter()
            .flat_map(|&r| scaled[r * dim..(r + 1) * dim].iter().copied())
            .collect();
        let q = net.forward(&x, chunk.len());
        for (k, &r) in chunk.iter().enumerate() {
            for a in 0..outs {
                let (qs, qt) = (q[k * outs + a], target[r * outs + a]);
                let d = (qs.clamp(-k_s, 0.0) - qt) as f64;
                se += d * d;
                let (cs, ct) = (cost_from_q(qs, k_s), cost_from_q(qt, k_s));
                let e = (cs - ct).abs() as f64;
                ae += e;
                if ct > 0.1 {
                    costly_ae += e;
                    costly += 1;
                }
                if e > 0.1 {
                    off += 1;
                }
                n += 1;
            }
        }
    }
    let n = n.max(1) as f64;
    Fit {
        q_mse: se / n,
        cost_mae: ae / n,
        cost_mae_where_costly: costly_ae / costly.max(1) as f64,
        off_by_over_0_1: off as f64 / n,
    }
}

/// The student's card: the teacher's (features, planner defaults, horizon), with the student's
/// id and a training record naming the teacher.
pub fn student_card(
    cfg: &DistillConfig,
    teacher_card: &ModelCard,
    d: &Distilled,
    evaluation: serde_json::Value,
) -> ModelCard {
    let mut card = teacher_card.clone();
    card.id = cfg.id.clone();
    card.description = if cfg.description.is_empty() {
        format!(
            "{} distilled into one {:?} network",
            teacher_card.id, cfg.hidden
        )
    } else {
        cfg.description.clone()
    };
    card.onnx = format!("{}.onnx", cfg.id);
    card.onnx_sha256 = None;
    card.features = crate::model::FeatureSpec::of(d.layout);
    card.training = serde_json::json!({
        "algorithm": "distillation: the student's Q_s regressed (mean squared error) on the teacher's, clamped to [−k_s, 0], over cells drawn where the planner prices in the teacher's training scenes",
        "teacher": teacher_card.id,
        "teacher_onnx_sha256": teacher_card.onnx_sha256,
        "config": cfg,
        "rows_train": d.rows_train,
        "rows_held_out": d.rows_held_out,
        "scenes": d.scenes,
        "held_out_before": d.before,
        "held_out_after": d.after,
        "wall_time_s": (d.wall_s * 10.0).round() / 10.0,
    });
    card.evaluation = evaluation;
    card
}
