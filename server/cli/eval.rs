//! `hplsv eval`: every planner on the seeded evaluation sets, the recorded pedestrians (open
//! or closed loop) and the held-out cluttered sets.

use std::path::PathBuf;
use std::sync::Arc;

use clap::Args;

use crate::model::cli::{ModelArgs, registry};
use crate::planner::{Limits, PlanService, PlannerKind};

use super::{init_tracing, parse_planner};

#[derive(Debug, Args)]
pub struct EvalArgs {
    /// No progress on stderr (a bar on a terminal, a line every 10 s otherwise); the tables on
    /// stdout stay.
    #[arg(long, short)]
    pub quiet: bool,
    /// Model id for hplsv (default: the default model).
    #[arg(long)]
    pub model: Option<String>,
    /// Seed of the evaluation sets.
    #[arg(long, default_value_t = 7)]
    pub seed: u64,
    /// Cases per set.
    #[arg(long, default_value_t = 100)]
    pub per_set: usize,
    /// Only this scenario's sets (default: every scenario's).
    #[arg(long)]
    pub scenario: Option<String>,
    /// Planners to run, comma-separated (default: all four).
    #[arg(long, value_delimiter = ',', value_parser = parse_planner)]
    pub planners: Vec<PlannerKind>,
    /// Override hplsv's w.
    #[arg(long)]
    pub w: Option<f64>,
    /// Override hplsv's k_thresh.
    #[arg(long)]
    pub k_thresh: Option<f64>,
    /// Also write the table as JSON to this file.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Also draw the paper's figures as PNG files into this directory.
    #[arg(long)]
    pub figures: Option<PathBuf>,
    /// Evaluate on people who move instead of the norm sets: a recorded pedestrian file
    /// (`frame id x y`, the ETH/UCY benchmark's format) or `crowd` (the social-force
    /// simulator). Each path is judged against everyone's real future; --per-set cases.
    #[arg(long)]
    pub people: Option<String>,
    /// With --people: the half of the recording cases come from, `dev` (the first, for
    /// tuning) or `test` (the second, for reporting).
    #[arg(long, default_value = "test")]
    pub split: String,
    /// With --people: robot speeds to judge at, m/s, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "0.8,1.2")]
    pub speeds: Vec<f64>,
    /// With --people: seconds between a recording's rows (10 frames), as the benchmark reads it.
    #[arg(long, default_value_t = crate::scenes::recorded::BENCHMARK_STEP_S)]
    pub step_s: f64,
    /// The held-out cluttered sets instead of the norm sets: queues and talking groups with at
    /// least three people standing about within 3 m who are not in them. Never tuned on.
    #[arg(long, conflicts_with = "people")]
    pub cluttered: bool,
    /// With --people: judge the planners in a closed loop, as a robot uses them: it replans every
    /// --replan-s from where it is with the people it then sees, follows each plan until the
    /// next, and is judged on what it drove (plain A* frozen, and every planner in space-time).
    #[arg(long)]
    pub closed_loop: bool,
    /// With --closed-loop: seconds between replans.
    #[arg(long, default_value_t = 0.5)]
    pub replan_s: f64,
    /// With --closed-loop: replan from scratch every time, without sending the plan being
    /// followed as `previous_path` (which the planner keeps unless a new path is cheaper by
    /// `params.switch_margin`).
    #[arg(long)]
    pub no_keep_previous: bool,
    /// With --closed-loop: an episode that has not arrived after this many seconds times out.
    #[arg(long, default_value_t = 60.0)]
    pub max_episode_s: f64,
    /// With --people: cut cases only from frames with at least this many people in view.
    #[arg(long, default_value_t = 3)]
    pub min_people: usize,
    /// With --people crowd: new groups per second entering the simulated square (default 0.35;
    /// about 2 fills it with 30–50 people).
    #[arg(long)]
    pub crowd_arrivals: Option<f64>,
    /// Plan params (JSON, as a request's `params`). With --people every plan starts from them,
    /// e.g. '{"time_step_s": 0.25, "walkers": {"personal": 0.7}}', the robot a point where they
    /// leave it unset, as in the norm sets; on the norm sets they are hplsv's (e.g.
    /// '{"c_floor": 0}'), with --w and --k-thresh on top.
    #[arg(long)]
    pub params: Option<String>,
    #[command(flatten)]
    pub models: ModelArgs,
}

/// `hplsv eval`: the sets chosen, planned by every planner asked for, the table printed.
pub(super) fn eval(a: EvalArgs) -> Result<(), String> {
    init_tracing("warn", false);
    let service = PlanService::new(Arc::new(registry(&a.models)), Limits::default());
    // on the norm sets --params are hplsv's (the sets fix the other planners' knobs),
    // with --w and --k-thresh on top
    let mut params: crate::planner::PlanParams = match &a.params {
        Some(j) => serde_json::from_str(j).map_err(|e| format!("--params: {e}"))?,
        None => Default::default(),
    };
    params.w = a.w.or(params.w);
    params.k_thresh = a.k_thresh.or(params.k_thresh);
    // every value checked once, up front: a plan with a bad one fails, and the sets
    // would report it as not found
    service
        .check_params(&params)
        .map_err(|e| format!("--params: {e}"))?;
    let mut planners = if a.planners.is_empty() {
        PlannerKind::all()
    } else {
        a.planners.clone()
    };
    if let Some(s) = &a.scenario
        && crate::scenario::by_name(s).is_none()
    {
        return Err(format!(
            "unknown scenario {s:?} (there are {})",
            crate::scenario::names().join(", ")
        ));
    }
    if service.registry().default_model().is_none() && a.model.is_none() {
        eprintln!("hplsv: no model installed; evaluating astar, proxemic and oracle only");
        planners.retain(|&p| !p.planner().learned());
    }
    if let Some(src) = &a.people {
        return eval_people(&service, &a, src, &planners);
    }
    if a.closed_loop {
        return Err(
            "--closed-loop judges people who move: give --people FILE or --people crowd".into(),
        );
    }
    let sets = if a.cluttered {
        crate::scenes::cluttered_sets_of(a.seed, a.per_set, a.scenario.as_deref())
    } else {
        crate::learn::eval::sets_of(a.seed, a.per_set, a.scenario.as_deref())
    };
    let total: usize = sets.iter().map(|s| s.scenes.len()).sum::<usize>() * planners.len();
    let mut progress = crate::progress::Progress::new(
        crate::progress::Mode::detect(a.quiet),
        "eval",
        total as u64,
        "plans",
    );
    let rows = crate::learn::eval::evaluate_with(
        &service,
        &sets,
        &planners,
        a.model.as_deref(),
        &params,
        &mut |done| progress.update(done, String::new),
    );
    progress.finish();
    print!("{}", crate::learn::eval::markdown(&rows));
    let model = match &a.model {
        Some(id) => service.registry().get(id),
        None => service.registry().default_model(),
    };
    if let Some(m) = model.filter(|m| m.is_available()) {
        let provider = crate::social::hplsv::Hplsv::for_model(&m, m.card.k_s, m.card.c_floor);
        let pricing = crate::learn::eval::entry_pricing(&provider, &sets)?;
        println!(
            "\nhplsv ({}): how it prices the moves into the zone",
            m.card.id
        );
        print!("{}", crate::learn::eval::pricing_markdown(&pricing));
    }
    if let Some(dir) = &a.figures {
        let names = crate::learn::figures::write_figures(&service, a.model.as_deref(), dir)?;
        eprintln!("wrote {} into {}", names.join(", "), dir.display());
    }
    if let Some(p) = &a.json {
        std::fs::write(p, serde_json::to_vec_pretty(&rows).expect("rows serialise"))
            .map_err(|e| format!("cannot write {}: {e}", p.display()))?;
    }
    Ok(())
}

/// `hplsv eval --people`: every planner, frozen and in space-time, and the clairvoyant bound
/// on cases cut from people who move.
fn eval_people(
    service: &PlanService,
    a: &EvalArgs,
    src: &str,
    planners: &[PlannerKind],
) -> Result<(), String> {
    use crate::learn::people;
    use crate::scenes::recorded::{CaseSpec, Recording, Split, cases};
    if !(a.step_s > 0.0 && a.step_s <= 10.0) {
        return Err(format!("--step-s {} must be in (0, 10]", a.step_s));
    }
    if a.speeds.is_empty() || a.speeds.iter().any(|&v| !(v > 0.0 && v <= 10.0)) {
        return Err("--speeds must be speeds in (0, 10] m/s".into());
    }
    let split = Split::parse(&a.split)?;
    if !(a.replan_s >= crate::learn::people::SAMPLE_S && a.replan_s <= 10.0) {
        return Err(format!("--replan-s {} must be in [0.1, 10]", a.replan_s));
    }
    if !(a.max_episode_s > a.replan_s && a.max_episode_s <= 600.0) {
        return Err(format!(
            "--max-episode-s {} must be above --replan-s and at most 600",
            a.max_episode_s
        ));
    }
    let params: crate::planner::PlanParams = match &a.params {
        Some(j) => serde_json::from_str(j).map_err(|e| format!("--params: {e}"))?,
        None => Default::default(),
    };
    service
        .check_params(&params)
        .map_err(|e| format!("--params: {e}"))?;
    let mut crowd = crate::scenes::crowd::Crowd::default();
    if let Some(r) = a.crowd_arrivals {
        if !(r > 0.0 && r <= 20.0) {
            return Err(format!("--crowd-arrivals {r} must be in (0, 20]"));
        }
        crowd.arrivals_per_s = r;
    }
    // a simulated crowd reacts to the robot: each path is judged against the crowd that saw it
    let (rec, futures) = if src == "crowd" {
        (
            crowd.simulate(a.seed),
            people::Futures::Reacting {
                crowd: &crowd,
                seed: a.seed,
            },
        )
    } else {
        (
            Recording::load(std::path::Path::new(src), a.step_s)?,
            people::Futures::Recorded,
        )
    };
    let spec = CaseSpec {
        cases: a.per_set,
        seed: a.seed,
        split,
        min_people: a.min_people,
        ..CaseSpec::default()
    };
    let cs = cases(&rec, &spec);
    if cs.is_empty() {
        return Err(format!("{src}: no cases could be cut"));
    }
    eprintln!(
        "{}: {} tracks, median speed {:.2} m/s at {} s per row; {} {} cases",
        rec.name,
        rec.tracks.len(),
        rec.median_speed(),
        rec.step_s,
        cs.len(),
        split.name()
    );
    let variants: Vec<people::Variant> = people::Variant::all()
        .into_iter()
        .filter(|v| planners.contains(&v.planner))
        .collect();
    let set = format!("{} {}", rec.name, split.name());
    let knobs = people::Knobs {
        model: a.model.clone(),
        params,
    };
    if a.closed_loop {
        return eval_closed_loop(a, &rec, futures, &set, &cs, &variants, &knobs, service);
    }
    let total = people::plans_needed(cs.len(), &variants, a.speeds.len());
    let mut progress = crate::progress::Progress::new(
        crate::progress::Mode::detect(a.quiet),
        format!("eval {set}"),
        total,
        "plans",
    );
    let rows = people::evaluate_with(
        service,
        &rec,
        futures,
        &set,
        &cs,
        &variants,
        &a.speeds,
        &knobs,
        &mut |done| progress.update(done, String::new),
    );
    progress.finish();
    print!("{}", people::markdown(&rows));
    if let Some(p) = &a.json {
        std::fs::write(p, serde_json::to_vec_pretty(&rows).expect("rows serialise"))
            .map_err(|e| format!("cannot write {}: {e}", p.display()))?;
    }
    Ok(())
}

/// `hplsv eval --people … --closed-loop`: the table of `learn::closed_loop`.
#[allow(clippy::too_many_arguments)]
fn eval_closed_loop(
    a: &EvalArgs,
    rec: &crate::scenes::recorded::Recording,
    futures: crate::learn::people::Futures<'_>,
    set: &str,
    cs: &[crate::scenes::recorded::Case],
    variants: &[crate::learn::people::Variant],
    knobs: &crate::learn::people::Knobs,
    service: &PlanService,
) -> Result<(), String> {
    use crate::learn::closed_loop;
    // the robot's loop: plain A* frozen (the baseline every row's time is measured against)
    // and every planner in space-time; the clairvoyant bound knows futures no robot sees
    let variants: Vec<crate::learn::people::Variant> = variants
        .iter()
        .copied()
        .filter(|v| !v.clairvoyant && (v.time_aware || v.planner == PlannerKind::Astar))
        .collect();
    let spec = closed_loop::LoopSpec {
        replan_s: a.replan_s,
        max_s: a.max_episode_s,
        keep_previous: !a.no_keep_previous,
        ..Default::default()
    };
    let total = closed_loop::episodes_needed(cs.len(), &variants, a.speeds.len());
    let mut progress = crate::progress::Progress::new(
        crate::progress::Mode::detect(a.quiet),
        format!("eval {set}, closed loop"),
        total,
        "episodes",
    );
    let rows = closed_loop::evaluate(
        service,
        rec,
        futures,
        set,
        cs,
        &variants,
        &a.speeds,
        knobs,
        &spec,
        &mut |done| progress.update(done, String::new),
    );
    progress.finish();
    print!("{}", closed_loop::markdown(&rows));
    if let Some(p) = &a.json {
        std::fs::write(p, serde_json::to_vec_pretty(&rows).expect("rows serialise"))
            .map_err(|e| format!("cannot write {}: {e}", p.display()))?;
    }
    Ok(())
}
