//! `hplsv train`, `hplsv distill` and `hplsv eval`: progress and summaries around the learning
//! library.

use std::sync::atomic::AtomicBool;

use crate::progress::{Mode, Progress};

use super::card::card;
use super::train::{TrainConfig, train as run_training, write_model};
use std::path::PathBuf;

use clap::Args;

#[derive(Debug, Args)]
pub struct TrainArgs {
    /// Training config (TOML); every field has a default, see models/queue-v8.toml.
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Override the config's seed.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Override the config's number of environment steps.
    #[arg(long)]
    pub steps: Option<usize>,
    /// Override the config's model id.
    #[arg(long)]
    pub id: Option<String>,
    /// Where to write the model.
    #[arg(long, env = "HPLSV_MODELS_DIR", default_value = "models")]
    pub out: PathBuf,
    /// Path of libonnxruntime.so, for the evaluation written into the card.
    #[arg(long, env = "HPLSV_ORT_DYLIB")]
    pub ort_dylib: Option<PathBuf>,
    /// No progress on stderr (a bar on a terminal, a line every 10 s otherwise); the summary
    /// on stdout stays.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Loads the config with the command-line overrides applied.
pub fn load_config(a: &TrainArgs) -> Result<TrainConfig, String> {
    let mut cfg = match &a.config {
        Some(p) => {
            let text = std::fs::read_to_string(p)
                .map_err(|e| format!("cannot read {}: {e}", p.display()))?;
            TrainConfig::from_toml(&text).map_err(|e| format!("{}: {e}", p.display()))?
        }
        None => TrainConfig::default(),
    };
    if let Some(s) = a.seed {
        cfg.seed = s;
    }
    if let Some(s) = a.steps {
        cfg.steps = s;
    }
    if let Some(id) = &a.id {
        cfg.id = id.clone();
    }
    cfg.validate().map_err(|e| format!("invalid config: {e}"))?;
    Ok(cfg)
}

pub fn train(a: TrainArgs) -> Result<(), String> {
    let cfg = load_config(&a)?;
    let mut progress = Progress::new(
        Mode::detect(a.quiet),
        format!("train {}", cfg.id),
        cfg.steps as u64,
        "steps",
    );
    let cancel = AtomicBool::new(false);
    let trained = run_training(&cfg, &cancel, &mut |p| {
        progress.update(p.step as u64, || {
            format!(
                "ε {:.2}, return {:.2}, zone steps/ep {:.2}, loss {:.4}",
                p.epsilon, p.mean_return, p.social_penalty, p.loss
            )
        });
    })
    .map_err(|e| e.to_string())?;
    let onnx = trained.onnx("hplsv train");
    progress.phase("evaluating the model on the card's sets (seed 7) …");
    let evaluation = super::eval::card_evaluation(&cfg, &onnx, a.ort_dylib.as_deref());
    let card = card(&cfg, &trained, evaluation);
    progress.phase("writing the card and the ONNX file");
    progress.finish();
    write_model(&a.out, &card, &onnx)
        .map_err(|e| format!("cannot write the model into {}: {e}", a.out.display()))?;
    let last = trained
        .curve
        .last()
        .cloned()
        .unwrap_or(super::train::CurvePoint {
            step: 0,
            episodes: 0,
            mean_return: 0.0,
            social_penalty: 0.0,
        });
    println!(
        "trained {} in {:.1} s: {} steps ({:.0} steps/s), {} updates ({:.0}/s), {} episodes; last 50 episodes: return {:.2}, zone steps {:.2}",
        cfg.id,
        trained.wall_s,
        trained.steps,
        trained.steps_per_s,
        trained.updates,
        trained.updates_per_s,
        trained.episodes,
        last.mean_return,
        last.social_penalty
    );
    let (ok, zone, ret) = super::train::greedy_rollouts(&trained.q_t, &cfg, 200, cfg.seed ^ 0xe7a1);
    println!(
        "greedy Q_T policy on 200 fresh episodes: goal reached {:.1} %, zone steps/episode {:.2}, return {:.2}",
        ok * 100.0,
        zone,
        ret
    );
    println!(
        "evaluation: {}",
        serde_json::to_string(&card.evaluation).unwrap_or_default()
    );
    println!(
        "wrote {}/{}.json and {}",
        a.out.display(),
        cfg.id,
        card.onnx
    );
    Ok(())
}

#[derive(Debug, Args)]
pub struct DistillArgs {
    /// Distillation config (TOML): `id`, `teacher` and optionally the student's `hidden`
    /// widths, `rows`, `epochs`…; see models/queue-v9s.toml.
    #[arg(long)]
    pub config: PathBuf,
    /// Directory of the teacher's card and ONNX file, and where the student is written.
    #[arg(long, env = "HPLSV_MODELS_DIR", default_value = "models")]
    pub models_dir: PathBuf,
    /// Path of libonnxruntime.so (the teacher runs on it).
    #[arg(long, env = "HPLSV_ORT_DYLIB")]
    pub ort_dylib: Option<PathBuf>,
    /// No progress on stderr.
    #[arg(long, short)]
    pub quiet: bool,
}

/// `hplsv distill`: trains a student on the teacher's Q_s, evaluates it and writes it as a
/// candidate (never the default) beside the teacher.
pub fn distill(a: DistillArgs) -> Result<(), String> {
    use super::distill::{DistillConfig, distill as run, student_card};
    let text = std::fs::read_to_string(&a.config)
        .map_err(|e| format!("cannot read {}: {e}", a.config.display()))?;
    let cfg =
        DistillConfig::from_toml(&text).map_err(|e| format!("{}: {e}", a.config.display()))?;
    cfg.validate()
        .map_err(|e| format!("{}: invalid config: {e}", a.config.display()))?;
    let rt = crate::model::runtime::init(&crate::model::runtime::resolve_dylib(
        a.ort_dylib.as_deref(),
    ));
    if let Some(why) = rt.unavailable_reason() {
        return Err(format!(
            "the teacher needs ONNX Runtime ({why}); run `{}`",
            crate::model::SETUP_COMMAND
        ));
    }
    let teacher_path = a.models_dir.join(format!("{}.json", cfg.teacher));
    let teacher = crate::model::Model::load(&teacher_path, &rt).map_err(|e| e.to_string())?;
    let teacher_cfg_path = cfg
        .teacher_config
        .as_ref()
        .map(PathBuf::from)
        .unwrap_or_else(|| a.models_dir.join(format!("{}.toml", cfg.teacher)));
    let teacher_cfg = load_config(&TrainArgs {
        config: Some(teacher_cfg_path),
        seed: None,
        steps: None,
        id: Some(cfg.id.clone()),
        out: a.models_dir.clone(),
        ort_dylib: None,
        quiet: a.quiet,
    })?;
    let d = run(
        &cfg,
        &teacher,
        &teacher.card,
        &teacher_cfg,
        &mut |epoch, fit| {
            if !a.quiet {
                eprintln!(
                    "epoch {epoch}/{}: held-out Q mse {:.5}, mean |Δc| {:.4} ({:.4} where the teacher's c > 0.1), {:.2} % off by > 0.1",
                    cfg.epochs,
                    fit.q_mse,
                    fit.cost_mae,
                    fit.cost_mae_where_costly,
                    fit.off_by_over_0_1 * 100.0
                );
            }
        },
    )?;
    let onnx = d.student.to_onnx("hplsv distill");
    if !a.quiet {
        eprintln!("evaluating {} on seed 7 …", cfg.id);
    }
    // the student's own layout (a cell student reads `people-cell`, not the teacher's rows)
    let student_cfg = TrainConfig {
        features: d.layout,
        ..teacher_cfg.clone()
    };
    let evaluation = super::eval::card_evaluation_with(&student_cfg, &onnx, &rt);
    let card = student_card(&cfg, &teacher.card, &d, evaluation);
    write_model(&a.models_dir, &card, &onnx).map_err(|e| {
        format!(
            "cannot write the model into {}: {e}",
            a.models_dir.display()
        )
    })?;
    println!(
        "distilled {} from {} in {:.1} s: {} rows from {} scenes ({} held out); held-out mean |Δc| {:.4} → {:.4}",
        cfg.id,
        cfg.teacher,
        d.wall_s,
        d.rows_train,
        d.scenes,
        d.rows_held_out,
        d.before.cost_mae,
        d.after.cost_mae
    );
    println!(
        "wrote {}/{}.json and {}",
        a.models_dir.display(),
        cfg.id,
        card.onnx
    );
    Ok(())
}
