//! Closed-loop evaluation, as a robot uses a planner: it replans every `replan_s` from where it
//! is, with the people it then sees (positions and velocities as a tracker reports them),
//! follows each plan's pose times until the next replan, and is judged on the trajectory it
//! drove — intrusions, close passes, crossings in front of walkers (`people::judge`), time to
//! goal, timeouts, standing still, reversals — and on its replans: latency, how many finished
//! within the period, and how often a new plan switched away from the one being followed.

use serde::{Deserialize, Serialize};

use super::people::{
    Futures, Judgement, Knobs, SAMPLE_S, Variant, judge, reacting, request_for, robot_at,
};
use crate::cancel::Cancel;
use crate::geometry::Vec2;
use crate::planner::{PlanService, PlannerKind};
use crate::predict::ConstantVelocity;
use crate::scene::{Person, Pose};
use crate::scenes::recorded::{Case, Recording};

/// The robot's loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopSpec {
    /// Seconds between replans.
    pub replan_s: f64,
    /// An episode that has not arrived after this many seconds is a timeout.
    pub max_s: f64,
    /// Arrived: this close to the goal, metres.
    pub arrive_m: f64,
    /// Whether each replan sends the plan being followed as `previous_path`, so that the
    /// planner keeps it unless a new one is cheaper by `params.switch_margin`.
    pub keep_previous: bool,
}

impl Default for LoopSpec {
    fn default() -> Self {
        LoopSpec {
            replan_s: 0.5,
            max_s: 60.0,
            // the plans' own goal tolerance (the point robot's is one cell) plus a cell
            arrive_m: 0.25,
            keep_previous: true,
        }
    }
}

/// A new plan that leaves the followed one by more than this within [`SWITCH_AHEAD_S`] is a
/// switch, metres.
pub const SWITCH_M: f64 = 0.3;
/// How far ahead of the robot a switch is looked for, seconds.
pub const SWITCH_AHEAD_S: f64 = 2.0;
/// A replan period in which the robot moved less than this, away from the goal, is standing
/// still, metres.
const STILL_M: f64 = 0.02;
/// Moves shorter than this are not read for reversals, metres.
const REVERSAL_MIN_M: f64 = 0.05;

/// One episode: what the robot drove and how its replans went.
#[derive(Debug, Clone, PartialEq)]
pub struct Episode {
    pub arrived: bool,
    /// Seconds until it arrived (or the limit).
    pub time_s: f64,
    /// The trajectory driven, one pose every `SAMPLE_S`, with its times.
    pub path: Vec<Pose>,
    pub times: Vec<f64>,
    /// Each replan's wall-clock latency, ms.
    pub latencies_ms: Vec<f64>,
    /// Replans that found no plan (or failed): the robot stood still that period.
    pub failed: usize,
    /// Replans whose plan left the followed one (see [`SWITCH_M`]).
    pub switches: usize,
    /// Replans that sent a followed plan, those whose rest the planner could price (it still
    /// led from the robot to the goal, free), and those that kept it.
    pub sent_previous: usize,
    pub priced_previous: usize,
    pub kept_previous: usize,
    /// Seconds spent standing still before arriving.
    pub still_s: f64,
    /// Periods whose move went against the period before's.
    pub reversals: usize,
}

/// The people the robot sees at `t` (seconds from the case's start): a tracker's report.
fn seen_at(rec: &Recording, t: f64) -> Vec<Person> {
    rec.people_at(t).into_iter().map(|(_, p)| p).collect()
}

/// Runs one episode of `case` with planner variant `v` at `speed`. With reacting futures the
/// crowd is simulated anew before each replan with the robot's trajectory so far (it sees the
/// robot where it has been, and where it stands now), so whom the robot sees has reacted to it.
#[allow(clippy::too_many_arguments)]
pub fn episode(
    service: &PlanService,
    rec: &Recording,
    futures: Futures<'_>,
    case: &Case,
    v: Variant,
    speed: f64,
    knobs: &Knobs,
    spec: &LoopSpec,
) -> (Episode, Judgement) {
    let goal = Vec2::new(case.scene.goal.x, case.scene.goal.y);
    let mut pose = case.scene.start;
    let mut path = vec![pose];
    let mut times = vec![0.0];
    let mut ep = Episode {
        arrived: false,
        time_s: spec.max_s,
        path: Vec::new(),
        times: Vec::new(),
        latencies_ms: Vec::new(),
        failed: 0,
        switches: 0,
        sent_previous: 0,
        priced_previous: 0,
        kept_previous: 0,
        still_s: 0.0,
        reversals: 0,
    };
    // the plan being followed, with the episode time it started at
    let mut followed: Option<(Vec<Pose>, Vec<f64>, f64)> = None;
    let mut last_move: Option<Vec2> = None;
    // the trajectory's samples a replan period holds
    let steps = (spec.replan_s / SAMPLE_S).round().max(1.0) as usize;
    let mut t = 0.0;
    let world = |path: &[Pose], times: &[f64]| -> Option<Recording> {
        match futures {
            Futures::Recorded => None,
            Futures::Reacting { crowd, seed } => {
                Some(reacting(crowd, seed, case.t0, path, times, spec.replan_s))
            }
        }
    };
    while t < spec.max_s - 1e-9 {
        let here = Vec2::new(pose.x, pose.y);
        if (here - goal).norm() <= spec.arrive_m {
            ep.arrived = true;
            ep.time_s = t;
            break;
        }
        let sim = world(&path, &times);
        let people = seen_at(sim.as_ref().unwrap_or(rec), case.t0 + t);
        let mut scene = case.scene.clone();
        scene.start = pose;
        scene.people = people;
        let mut req = request_for(scene, v, speed, knobs);
        if spec.keep_previous
            && let Some((fp, ft, t_from)) = &followed
        {
            // what a robot holds of its plan: the poses from the one it last passed (the
            // waits it has already waited are behind it)
            let from = ft
                .iter()
                .rposition(|&x| x <= t - t_from + 1e-9)
                .unwrap_or(0);
            req.previous_path = fp[from..].to_vec();
            ep.sent_previous += 1;
        }
        let t_plan = std::time::Instant::now();
        let r = service.plan_predicted(&req, &Cancel::new(), &ConstantVelocity);
        ep.latencies_ms.push(t_plan.elapsed().as_secs_f64() * 1e3);
        let before = here;
        match r {
            Ok(r) if r.found && !r.path.is_empty() => {
                ep.priced_previous += usize::from(r.previous_cost.is_some());
                ep.kept_previous += usize::from(r.kept_previous);
                if let Some((fp, ft, t_from)) = &followed
                    && leaves(fp, ft, t - t_from, &r.path, &r.times)
                {
                    ep.switches += 1;
                }
                for s in 1..=steps {
                    let dt = s as f64 * SAMPLE_S;
                    let p = robot_at(&r.path, &r.times, dt);
                    pose = Pose {
                        x: p.x,
                        y: p.y,
                        yaw: yaw_at(&r.path, &r.times, dt),
                    };
                    path.push(pose);
                    times.push(t + dt);
                }
                followed = Some((r.path, r.times, t));
            }
            _ => {
                // no plan: the robot holds still for the period, and keeps no plan to follow
                ep.failed += 1;
                followed = None;
                for s in 1..=steps {
                    path.push(pose);
                    times.push(t + s as f64 * SAMPLE_S);
                }
            }
        }
        t += steps as f64 * SAMPLE_S;
        let moved = Vec2::new(pose.x, pose.y) - before;
        if moved.norm() < STILL_M {
            ep.still_s += steps as f64 * SAMPLE_S;
        }
        if moved.norm() >= REVERSAL_MIN_M {
            if last_move.is_some_and(|m| m.dot(&moved) < 0.0) {
                ep.reversals += 1;
            }
            last_move = Some(moved);
        }
    }
    let j = match world(&path, &times) {
        Some(sim) => judge(&sim, case.t0, &path, &times),
        None => judge(rec, case.t0, &path, &times),
    };
    ep.path = path;
    ep.times = times;
    (ep, j)
}

/// The robot's heading at `t` along a plan: turning in place between two poses, it is part of
/// the way round (the shorter way), so a turn longer than the replan period is not begun anew
/// from its first heading at every replan.
fn yaw_at(path: &[Pose], times: &[f64], t: f64) -> f64 {
    let k = times.partition_point(|&x| x <= t);
    if k == 0 {
        return path[0].yaw;
    }
    if k >= path.len() {
        return path[path.len() - 1].yaw;
    }
    let (a, b) = (path[k - 1].yaw, path[k].yaw);
    let u = ((t - times[k - 1]) / (times[k] - times[k - 1]).max(1e-12)).clamp(0.0, 1.0);
    let d = (b - a + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
    a + d * u
}

/// Whether a new plan leaves the followed one: some point of the new plan within
/// [`SWITCH_AHEAD_S`] is farther than [`SWITCH_M`] from where the followed plan would have put
/// the robot at the same time. `since` is how long the followed plan has been followed.
fn leaves(old: &[Pose], old_t: &[f64], since: f64, new: &[Pose], new_t: &[f64]) -> bool {
    let n = (SWITCH_AHEAD_S / SAMPLE_S).round() as usize;
    (1..=n).any(|k| {
        let dt = k as f64 * SAMPLE_S;
        (robot_at(new, new_t, dt) - robot_at(old, old_t, since + dt)).norm() > SWITCH_M
    })
}

/// One row of the closed-loop table: a planner on a set at one robot speed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LoopRow {
    pub set: String,
    pub planner: String,
    pub speed: f64,
    pub episodes: usize,
    pub arrived_pct: f64,
    /// Episodes that had not arrived by the limit.
    pub timeouts: usize,
    /// Of all episodes, driven trajectories within 0.5 m of someone at the same time, %.
    pub intrusion_pct: f64,
    pub close_pct: f64,
    pub front_pct: f64,
    /// Mean time to goal over plain A*'s (frozen, closed loop), on episodes both arrived in.
    pub time_vs_astar: f64,
    /// Replans whose plan left the followed one, % of replans that had one to leave.
    pub switch_pct: f64,
    /// Of the replans that sent the followed plan: those whose rest could be priced (still
    /// free, from the robot to the goal), and those that kept it, %.
    pub priced_pct: f64,
    pub kept_pct: f64,
    /// Mean seconds an episode stood still.
    pub still_s: f64,
    /// Episodes with at least one reversal.
    pub reversing_episodes: usize,
    pub replans: usize,
    /// Replans that found no plan, %.
    pub failed_pct: f64,
    pub latency_p50_ms: f64,
    pub latency_p95_ms: f64,
    /// Replans that finished within the replan period, %.
    pub within_period_pct: f64,
}

/// Every variant's episodes on every case, one row per (variant, speed), with plain A*
/// (frozen) as the time baseline. `on_episode` is called with the episodes done.
#[allow(clippy::too_many_arguments)]
pub fn evaluate(
    service: &PlanService,
    rec: &Recording,
    futures: Futures<'_>,
    set: &str,
    cases: &[Case],
    variants: &[Variant],
    speeds: &[f64],
    knobs: &Knobs,
    spec: &LoopSpec,
    on_episode: &mut dyn FnMut(u64),
) -> Vec<LoopRow> {
    let base = Variant {
        planner: PlannerKind::Astar,
        time_aware: false,
        clairvoyant: false,
    };
    let mut done = 0u64;
    let mut run = |c: &Case, v: Variant, speed: f64| {
        let r = episode(service, rec, futures, c, v, speed, knobs, spec);
        done += 1;
        on_episode(done);
        r
    };
    let mut rows = Vec::new();
    for &speed in speeds {
        let astar: Vec<(Episode, Judgement)> = cases.iter().map(|c| run(c, base, speed)).collect();
        for &v in variants {
            let eps: Vec<(Episode, Judgement)> = if v == base {
                astar.clone()
            } else {
                cases.iter().map(|c| run(c, v, speed)).collect()
            };
            rows.push(row(set, &v.label(), speed, &eps, &astar, spec));
        }
    }
    rows
}

/// Episodes `evaluate` runs.
pub fn episodes_needed(cases: usize, variants: &[Variant], speeds: usize) -> u64 {
    let others = variants
        .iter()
        .filter(|v| v.planner != PlannerKind::Astar || v.time_aware)
        .count();
    (cases * speeds * (1 + others)) as u64
}

fn row(
    set: &str,
    label: &str,
    speed: f64,
    eps: &[(Episode, Judgement)],
    astar: &[(Episode, Judgement)],
    spec: &LoopSpec,
) -> LoopRow {
    let n = eps.len().max(1) as f64;
    let mut lat: Vec<f64> = eps
        .iter()
        .flat_map(|(e, _)| e.latencies_ms.iter().copied())
        .collect();
    lat.sort_by(f64::total_cmp);
    let pick = |q: f64| {
        lat.get(((lat.len() as f64 * q).ceil() as usize).saturating_sub(1))
            .copied()
            .unwrap_or(0.0)
    };
    let replans = lat.len();
    let period_ms = spec.replan_s * 1e3;
    let (mut ratio, mut both) = (0.0, 0usize);
    for ((e, _), (a, _)) in eps.iter().zip(astar) {
        if e.arrived && a.arrived && a.time_s > 0.0 {
            ratio += e.time_s / a.time_s;
            both += 1;
        }
    }
    // a replan can switch only when a plan was being followed: after the first, less failures
    let could_switch: usize = eps
        .iter()
        .map(|(e, _)| e.latencies_ms.len().saturating_sub(1 + e.failed))
        .sum();
    let count = |f: &dyn Fn(&(Episode, Judgement)) -> bool| eps.iter().filter(|e| f(e)).count();
    let sum = |f: &dyn Fn(&Episode) -> usize| eps.iter().map(|(e, _)| f(e)).sum::<usize>();
    LoopRow {
        set: set.to_string(),
        planner: label.to_string(),
        speed,
        episodes: eps.len(),
        arrived_pct: 100.0 * count(&|(e, _)| e.arrived) as f64 / n,
        timeouts: count(&|(e, _)| !e.arrived),
        intrusion_pct: 100.0 * count(&|(_, j)| j.intrusion) as f64 / n,
        close_pct: 100.0 * count(&|(_, j)| j.close) as f64 / n,
        front_pct: 100.0 * count(&|(_, j)| j.front) as f64 / n,
        time_vs_astar: if both > 0 {
            ratio / both as f64
        } else {
            f64::NAN
        },
        switch_pct: 100.0 * eps.iter().map(|(e, _)| e.switches).sum::<usize>() as f64
            / could_switch.max(1) as f64,
        priced_pct: 100.0 * sum(&|e| e.priced_previous) as f64
            / sum(&|e| e.sent_previous).max(1) as f64,
        kept_pct: 100.0 * sum(&|e| e.kept_previous) as f64
            / sum(&|e| e.sent_previous).max(1) as f64,
        still_s: eps.iter().map(|(e, _)| e.still_s).sum::<f64>() / n,
        reversing_episodes: count(&|(e, _)| e.reversals > 0),
        replans,
        failed_pct: 100.0 * eps.iter().map(|(e, _)| e.failed).sum::<usize>() as f64
            / replans.max(1) as f64,
        latency_p50_ms: pick(0.5),
        latency_p95_ms: pick(0.95),
        within_period_pct: 100.0 * lat.iter().filter(|&&l| l <= period_ms).count() as f64
            / replans.max(1) as f64,
    }
}

/// The table as Markdown.
pub fn markdown(rows: &[LoopRow]) -> String {
    let mut s = String::from(
        "| set | speed m/s | planner | episodes | arrived % | timeouts | intrusion % | close % | in front % | time vs astar | switches % of replans | rest priced % | kept % | still s | reversing episodes | replans | failed % | latency p50 ms | p95 | within period % |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        s.push_str(&format!(
            "| {} | {:.1} | {} | {} | {:.1} | {} | {:.1} | {:.1} | {:.1} | {:.3} | {:.1} | {:.1} | {:.1} | {:.2} | {} | {} | {:.1} | {:.1} | {:.1} | {:.1} |\n",
            r.set,
            r.speed,
            r.planner,
            r.episodes,
            r.arrived_pct,
            r.timeouts,
            r.intrusion_pct,
            r.close_pct,
            r.front_pct,
            r.time_vs_astar,
            r.switch_pct,
            r.priced_pct,
            r.kept_pct,
            r.still_s,
            r.reversing_episodes,
            r.replans,
            r.failed_pct,
            r.latency_p50_ms,
            r.latency_p95_ms,
            r.within_period_pct,
        ));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{ModelRegistry, Runtime};
    use crate::planner::Limits;
    use crate::scene::{Goal, MapSpec, Origin, Scene};
    use crate::scenes::recorded::Track;
    use std::sync::Arc;

    fn service() -> PlanService {
        PlanService::new(
            Arc::new(ModelRegistry::empty(Runtime::Unavailable(
                "not needed".into(),
            ))),
            Limits::default(),
        )
    }

    /// A robot 6 m west of its goal on a free 10 × 4 m floor at 0.1 m; `rec` says who is there.
    fn case() -> Case {
        Case {
            scene: Scene {
                map: MapSpec {
                    width: 100,
                    height: 40,
                    resolution: 0.1,
                    origin: Origin::at(0.0, 0.0),
                    data: None,
                },
                start: Pose {
                    x: 2.05,
                    y: 2.05,
                    yaw: 0.0,
                },
                goal: Goal {
                    x: 8.05,
                    y: 2.05,
                    yaw: None,
                },
                people: Vec::new(),
                allow_unknown: true,
            },
            t0: 0.0,
            tracks: Vec::new(),
        }
    }

    fn astar() -> Variant {
        Variant {
            planner: PlannerKind::Astar,
            time_aware: false,
            clairvoyant: false,
        }
    }

    /// The episode of `case()` with plain A* (frozen) at 1 m/s.
    fn drive(rec: &Recording, spec: &LoopSpec) -> (Episode, Judgement) {
        episode(
            &service(),
            rec,
            Futures::Recorded,
            &case(),
            astar(),
            1.0,
            &Knobs::default(),
            spec,
        )
    }

    #[test]
    fn on_an_empty_floor_the_robot_drives_its_plan_to_the_goal() {
        let rec = Recording {
            name: "nobody".into(),
            step_s: 0.4,
            tracks: Vec::new(),
        };
        let spec = LoopSpec::default();
        let (ep, j) = drive(&rec, &spec);
        assert!(ep.arrived, "{ep:?}");
        // 6 m at 1 m/s, arriving within 0.25 m: between 5.5 and 6.5 s, a replan every 0.5 s
        assert!(ep.time_s >= 5.5 && ep.time_s <= 6.5, "{}", ep.time_s);
        assert_eq!(ep.latencies_ms.len(), (ep.time_s / 0.5).round() as usize);
        assert_eq!((ep.failed, ep.switches, ep.reversals), (0, 0, 0));
        assert_eq!(ep.still_s, 0.0);
        assert_eq!(ep.path.len(), ep.times.len());
        assert!(!j.intrusion && j.min_distance.is_infinite());
        let end = ep.path.last().unwrap();
        assert!((end.x - 8.05).hypot(end.y - 2.05) <= 0.25);
    }

    #[test]
    fn each_replan_sees_the_people_as_they_are_then() {
        // somebody stands on the robot's line 2 m ahead for 1.5 s, then walks off north and
        // out of the recording: the first plans go round them, the later ones straight on
        let mut t = vec![0.0, 1.5];
        let mut p = vec![Vec2::new(4.05, 2.05), Vec2::new(4.05, 2.05)];
        for k in 1..=5 {
            t.push(1.5 + k as f64 * 0.4);
            p.push(Vec2::new(4.05, 2.05 + k as f64 * 0.6));
        }
        let rec = Recording {
            name: "steps aside".into(),
            step_s: 0.4,
            tracks: vec![Track {
                id: "1".into(),
                t,
                p,
            }],
        };
        // replanning from scratch, the first plan's detour is left once they have gone
        let spec = LoopSpec {
            keep_previous: false,
            ..LoopSpec::default()
        };
        let (ep, _) = drive(&rec, &spec);
        assert!(ep.arrived, "{ep:?}");
        assert!(ep.switches >= 1, "{ep:?}");
        assert_eq!(ep.sent_previous, 0);
        // sending the plan followed, the planner keeps it while no new one is cheaper by the
        // margin: fewer switches, and the robot still arrives
        let (kept, _) = drive(&rec, &LoopSpec::default());
        assert!(kept.arrived, "{kept:?}");
        assert!(kept.sent_previous > 0 && kept.kept_previous > 0, "{kept:?}");
        assert!(kept.priced_previous >= kept.kept_previous);
        assert!(
            kept.switches <= ep.switches,
            "{} > {}",
            kept.switches,
            ep.switches
        );
        // it never drove through where they stood while they stood there
        for (q, &s) in ep.path.iter().zip(&ep.times) {
            if s <= 1.5 {
                assert!((q.x - 4.05).hypot(q.y - 2.05) > 0.25, "{q:?} at {s}");
            }
        }
        // against a frozen plan made once at the start, which keeps the detour to the end
        let once = LoopSpec {
            replan_s: 60.0,
            max_s: 120.0,
            ..spec
        };
        let (frozen, _) = drive(&rec, &once);
        assert_eq!(frozen.latencies_ms.len(), 1);
        let lateral = |e: &Episode| {
            e.path
                .iter()
                .map(|q| (q.y - 2.05).abs())
                .fold(0.0, f64::max)
        };
        assert!(lateral(&frozen) > 0.2, "the frozen plan detours");
        let late = |e: &Episode| {
            e.path
                .iter()
                .zip(&e.times)
                .filter(|(q, _)| q.x > 5.5)
                .map(|(q, _)| (q.y - 2.05).abs())
                .fold(0.0, f64::max)
        };
        assert!(
            late(&ep) < late(&frozen) || late(&ep) < 0.15,
            "replanned: {} off the line past x = 5.5, frozen {}",
            late(&ep),
            late(&frozen)
        );
    }
}
