//! Evaluation against people's real futures: every planner on cases cut from recorded (or
//! simulated) pedestrians, each path followed on its own pose times and compared every 0.1 s
//! with where everyone really was — intrusions, close passes and crossings just in front of a
//! walker — beside a clairvoyant bound: the space-time oracle told the true futures.

use serde::{Deserialize, Serialize};

use crate::cancel::Cancel;
use crate::geometry::Vec2;
use crate::planner::{PlanRequest, PlanResponse, PlanService, PlannerKind};
use crate::predict::ConstantVelocity;
use crate::scene::Pose;
use crate::scenes::recorded::{Case, Recording, Truth, everyone_within};

/// Closer than this to a person at the same time is an intrusion, metres.
pub const INTRUSION_M: f64 = 0.5;
/// Closer than this is a close pass, metres.
pub const CLOSE_M: f64 = 0.3;
/// Being where a walker will be within this many seconds is crossing in front of them.
pub const FRONT_S: f64 = 2.0;
/// How often a path is compared with the people, seconds.
pub const SAMPLE_S: f64 = 0.1;
/// The clairvoyant's horizon: it knows everyone's future this far, seconds (the longest plans
/// of these cases take about as long).
pub const CLAIRVOYANT_HORIZON_S: f64 = 30.0;

/// What a path did to the people around it.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Judgement {
    pub intrusion: bool,
    pub close: bool,
    pub front: bool,
    /// The closest anyone came, metres.
    pub min_distance: f64,
}

/// Where a robot following `path` on `times` is at `t` (at the goal after the last pose).
pub fn robot_at(path: &[Pose], times: &[f64], t: f64) -> Vec2 {
    let k = times.partition_point(|&x| x <= t);
    if k == 0 {
        return Vec2::new(path[0].x, path[0].y);
    }
    if k >= path.len() {
        let p = path[path.len() - 1];
        return Vec2::new(p.x, p.y);
    }
    let (a, b) = (path[k - 1], path[k]);
    let u = ((t - times[k - 1]) / (times[k] - times[k - 1]).max(1e-12)).clamp(0.0, 1.0);
    Vec2::new(a.x + (b.x - a.x) * u, a.y + (b.y - a.y) * u)
}

/// Judges a path (with its times from `t0` on) against every track of the recording, from the
/// start until the robot arrives.
pub fn judge(rec: &Recording, t0: f64, path: &[Pose], times: &[f64]) -> Judgement {
    let mut j = Judgement {
        min_distance: f64::INFINITY,
        ..Default::default()
    };
    let Some(&end) = times.last() else {
        return j;
    };
    let near: Vec<&crate::scenes::recorded::Track> = rec
        .tracks
        .iter()
        .filter(|tr| {
            tr.t.first().is_some_and(|&a| a <= t0 + end + FRONT_S)
                && tr.t.last().is_some_and(|&b| b >= t0)
        })
        .collect();
    let steps = (end / SAMPLE_S).ceil() as usize;
    let ahead = (FRONT_S / SAMPLE_S).round() as usize;
    for s in 0..=steps {
        let t = (s as f64 * SAMPLE_S).min(end);
        let r = robot_at(path, times, t);
        for tr in &near {
            let Some(p) = tr.at(t0 + t) else { continue };
            let d = (p - r).norm();
            j.min_distance = j.min_distance.min(d);
            j.intrusion |= d < INTRUSION_M;
            j.close |= d < CLOSE_M;
            if j.front {
                continue;
            }
            let walking = tr
                .velocity_at(t0 + t, rec.step_s)
                .is_some_and(|v| v.norm() > crate::scene::WALKING_MIN_SPEED);
            if walking {
                // the robot stands where this walker will be within FRONT_S
                j.front = (0..=ahead).any(|a| {
                    tr.at(t0 + t + a as f64 * SAMPLE_S)
                        .is_some_and(|q| (q - r).norm() < INTRUSION_M)
                });
            }
        }
    }
    j
}

/// A planner as the table names it: which planner, planned in space-time or not, and whether
/// it is told the true futures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variant {
    pub planner: PlannerKind,
    pub time_aware: bool,
    pub clairvoyant: bool,
}

impl Variant {
    pub fn label(&self) -> String {
        if self.clairvoyant {
            "clairvoyant (space-time oracle, true futures)".to_string()
        } else if self.time_aware {
            format!("{} (space-time)", self.planner.name())
        } else {
            self.planner.name().to_string()
        }
    }

    /// The four planners frozen at the frame, the same four in space-time, the clairvoyant bound.
    pub fn all() -> Vec<Variant> {
        let mut v = Vec::new();
        for time_aware in [false, true] {
            for planner in PlannerKind::all() {
                v.push(Variant {
                    planner,
                    time_aware,
                    clairvoyant: false,
                });
            }
        }
        v.push(Variant {
            planner: PlannerKind::Oracle,
            time_aware: true,
            clairvoyant: true,
        });
        v
    }
}

/// One row of the table: a planner on a set at one robot speed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PeopleRow {
    pub set: String,
    pub planner: String,
    pub speed: f64,
    pub cases: usize,
    pub found_pct: f64,
    /// Found paths that come within 0.5 m of someone at the same time, %.
    pub intrusion_pct: f64,
    /// Within 0.3 m, %.
    pub close_pct: f64,
    /// Where a walker would be within 2 s, %.
    pub front_pct: f64,
    /// Mean length over plain A*'s (frozen), on cases both found.
    pub length_vs_astar: f64,
    /// Mean arrival time over plain A*'s, on cases both found.
    pub time_vs_astar: f64,
    pub mean_waits: f64,
    pub mean_ms: f64,
    pub p95_ms: f64,
}

/// What every plan of an evaluation shares beyond its case and variant.
#[derive(Debug, Clone, Default)]
pub struct Knobs {
    /// hplsv's model (default: the service's choice).
    pub model: Option<String>,
    /// The params every plan starts from (the point robot where they leave it unset).
    pub params: crate::planner::PlanParams,
}

/// The request a variant makes of a scene at `speed`: the knobs' params on the point robot
/// where they leave it unset, the knobs' model for hplsv.
pub fn request_for(
    scene: crate::scene::Scene,
    v: Variant,
    speed: f64,
    knobs: &Knobs,
) -> PlanRequest {
    let mut req = PlanRequest::from_scene(scene, v.planner);
    if v.planner == PlannerKind::Hplsv {
        req.model = knobs.model.clone();
    }
    req.params = knobs.params.clone().or_point_robot();
    req.params.robot_speed = Some(speed);
    req.params.time_aware = Some(v.time_aware);
    req
}

/// Plans one case with one variant at `speed`.
pub fn plan_case(
    service: &PlanService,
    rec: &Recording,
    case: &Case,
    v: Variant,
    speed: f64,
    knobs: &Knobs,
) -> Option<PlanResponse> {
    let mut scene = case.scene.clone();
    let mut tracks = case.tracks.clone();
    if v.clairvoyant {
        // everyone who will be there, not only those in view now
        (scene.people, tracks) = everyone_within(rec, case.t0, CLAIRVOYANT_HORIZON_S);
    }
    let mut req = request_for(scene, v, speed, knobs);
    if v.clairvoyant {
        req.params.prediction_horizon_s = Some(CLAIRVOYANT_HORIZON_S);
        // its futures are true: nothing to widen for
        if let Some(w) = req.params.scenarios.get_mut(crate::scenario::walkers::NAME)
            && let Some(o) = w.as_object_mut()
        {
            o.remove("spread");
        }
        let truth = Truth {
            rec,
            t0: case.t0,
            tracks,
        };
        service.plan_predicted(&req, &Cancel::new(), &truth).ok()
    } else {
        service
            .plan_predicted(&req, &Cancel::new(), &ConstantVelocity)
            .ok()
    }
}

/// What a path is judged against: the recording as it was, or a simulated crowd that sees the
/// robot from the case's moment on and reacts to it.
#[derive(Clone, Copy)]
pub enum Futures<'a> {
    Recorded,
    Reacting {
        crowd: &'a crate::scenes::crowd::Crowd,
        seed: u64,
    },
}

/// The crowd of `seed` that sees a robot following `path` on `times` from `t0` on (standing at
/// its last pose after), simulated only as long as judging it needs — `extra_s` more, and
/// [`FRONT_S`] — since the crowd of a seed is the same up to any time.
pub fn reacting(
    crowd: &crate::scenes::crowd::Crowd,
    seed: u64,
    t0: f64,
    path: &[Pose],
    times: &[f64],
    extra_s: f64,
) -> Recording {
    let end = times.last().copied().unwrap_or(0.0);
    let short = crate::scenes::crowd::Crowd {
        duration_s: t0 + end + extra_s + FRONT_S + 1.0,
        ..*crowd
    };
    let at = |t: f64| robot_at(path, times, t - t0);
    let robot = crate::scenes::crowd::RobotPath {
        from_s: t0,
        at: &at,
    };
    short.simulate_with(seed, Some(&robot))
}

/// Judges a plan of a case against `futures`.
pub fn judge_case(
    rec: &Recording,
    futures: Futures<'_>,
    case: &Case,
    path: &[Pose],
    times: &[f64],
) -> Judgement {
    match futures {
        Futures::Recorded => judge(rec, case.t0, path, times),
        Futures::Reacting { crowd, seed } => judge(
            &reacting(crowd, seed, case.t0, path, times, 0.0),
            case.t0,
            path,
            times,
        ),
    }
}

/// Every variant on every case, judged, one row per (variant, speed).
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
) -> Vec<PeopleRow> {
    evaluate_with(
        service,
        rec,
        futures,
        set,
        cases,
        variants,
        speeds,
        knobs,
        &mut |_| {},
    )
}

/// How many plans `evaluate` makes: a* once per case and speed, then each other variant.
pub fn plans_needed(cases: usize, variants: &[Variant], speeds: usize) -> u64 {
    let base = Variant {
        planner: PlannerKind::Astar,
        time_aware: false,
        clairvoyant: false,
    };
    let others = variants.iter().filter(|&&v| v != base).count();
    (cases * speeds * (1 + others)) as u64
}

/// `evaluate`, calling `on_plan` with the number of plans done after each one.
#[allow(clippy::too_many_arguments)]
pub fn evaluate_with(
    service: &PlanService,
    rec: &Recording,
    futures: Futures<'_>,
    set: &str,
    cases: &[Case],
    variants: &[Variant],
    speeds: &[f64],
    knobs: &Knobs,
    on_plan: &mut dyn FnMut(u64),
) -> Vec<PeopleRow> {
    let mut done = 0u64;
    let mut plan = |c: &Case, v: Variant, speed: f64| {
        let r = plan_case(service, rec, c, v, speed, knobs);
        done += 1;
        on_plan(done);
        r
    };
    let mut rows = Vec::new();
    for &speed in speeds {
        let base = Variant {
            planner: PlannerKind::Astar,
            time_aware: false,
            clairvoyant: false,
        };
        let astar: Vec<Option<PlanResponse>> = cases.iter().map(|c| plan(c, base, speed)).collect();
        for &v in variants {
            let runs: Vec<Option<PlanResponse>> = if v == base {
                astar.clone()
            } else {
                cases.iter().map(|c| plan(c, v, speed)).collect()
            };
            rows.push(row(
                rec,
                futures,
                set,
                cases,
                &v.label(),
                speed,
                &runs,
                &astar,
            ));
        }
    }
    rows
}

#[allow(clippy::too_many_arguments)]
fn row(
    rec: &Recording,
    futures: Futures<'_>,
    set: &str,
    cases: &[Case],
    label: &str,
    speed: f64,
    runs: &[Option<PlanResponse>],
    astar: &[Option<PlanResponse>],
) -> PeopleRow {
    let (mut found, mut intr, mut close, mut front, mut waits) = (0usize, 0, 0, 0, 0usize);
    let (mut len_sum, mut time_sum, mut both) = (0.0, 0.0, 0usize);
    let mut ms = Vec::new();
    for ((c, r), a) in cases.iter().zip(runs).zip(astar) {
        let Some(r) = r else { continue };
        ms.push(r.timing_ms);
        if !r.found {
            continue;
        }
        found += 1;
        waits += r.waits;
        let j = judge_case(rec, futures, c, &r.path, &r.times);
        intr += j.intrusion as usize;
        close += j.close as usize;
        front += j.front as usize;
        if let Some(a) = a.as_ref().filter(|a| a.found && a.length_m > 0.0) {
            len_sum += r.length_m / a.length_m;
            time_sum += r.times.last().copied().unwrap_or(0.0)
                / a.times.last().copied().unwrap_or(1.0).max(1e-9);
            both += 1;
        }
    }
    ms.sort_by(f64::total_cmp);
    let pct = |n: usize| 100.0 * n as f64 / found.max(1) as f64;
    PeopleRow {
        set: set.to_string(),
        planner: label.to_string(),
        speed,
        cases: cases.len(),
        found_pct: 100.0 * found as f64 / cases.len().max(1) as f64,
        intrusion_pct: pct(intr),
        close_pct: pct(close),
        front_pct: pct(front),
        length_vs_astar: len_sum / both.max(1) as f64,
        time_vs_astar: time_sum / both.max(1) as f64,
        mean_waits: waits as f64 / found.max(1) as f64,
        mean_ms: ms.iter().sum::<f64>() / ms.len().max(1) as f64,
        p95_ms: ms
            .get(((ms.len() as f64 * 0.95).ceil() as usize).saturating_sub(1))
            .copied()
            .unwrap_or(0.0),
    }
}

/// The table as Markdown.
pub fn markdown(rows: &[PeopleRow]) -> String {
    let mut s = String::from(
        "| set | speed m/s | planner | cases | found % | intrusion % (< 0.5 m) | close % (< 0.3 m) | in front of a walker % (0–2 s) | length vs astar | time vs astar | waits | plan ms mean | p95 |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        s.push_str(&format!(
            "| {} | {:.1} | {} | {} | {:.1} | {:.1} | {:.1} | {:.1} | {:.3} | {:.3} | {:.2} | {:.1} | {:.1} |\n",
            r.set,
            r.speed,
            r.planner,
            r.cases,
            r.found_pct,
            r.intrusion_pct,
            r.close_pct,
            r.front_pct,
            r.length_vs_astar,
            r.time_vs_astar,
            r.mean_waits,
            r.mean_ms,
            r.p95_ms
        ));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenes::recorded::Track;

    fn walker_across() -> Recording {
        // one person walking +y through x = 2 at 1 m/s, from y = -3 at t = 0 to y = 3 at 6 s
        let t: Vec<f64> = (0..=15).map(|k| k as f64 * 0.4).collect();
        Recording {
            name: "toy".into(),
            step_s: 0.4,
            tracks: vec![Track {
                id: "1".into(),
                p: t.iter().map(|&t| Vec2::new(2.0, -3.0 + t)).collect(),
                t,
            }],
        }
    }

    fn line(speed: f64, delay: f64) -> (Vec<Pose>, Vec<f64>) {
        // along y = 0 from x = 0 to x = 4, after waiting `delay` s at the start
        let mut path = vec![Pose {
            x: 0.0,
            y: 0.0,
            yaw: 0.0,
        }];
        let mut times = vec![0.0];
        if delay > 0.0 {
            path.push(path[0]);
            times.push(delay);
        }
        for k in 1..=40 {
            path.push(Pose {
                x: k as f64 * 0.1,
                y: 0.0,
                yaw: 0.0,
            });
            times.push(delay + k as f64 * 0.1 / speed);
        }
        (path, times)
    }

    #[test]
    fn a_path_is_judged_by_where_people_really_are_when_the_robot_is_there() {
        let rec = walker_across();
        // at 1 m/s the robot is at x = 2 at t = 2 s; the walker is at y = -1 then: passing
        // 1 m in front of them, no intrusion (table: delay, intrusion, front)
        let cases = [(0.0, false, true), (1.0, true, true), (7.0, false, false)];
        for (delay, intrusion, front) in cases {
            let (p, t) = line(1.0, delay);
            let j = judge(&rec, 0.0, &p, &t);
            assert_eq!(j.intrusion, intrusion, "delay {delay}: {j:?}");
            assert_eq!(j.front, front, "delay {delay}: {j:?}");
        }
        // later in the recording the same path meets nobody
        let (p, t) = line(1.0, 0.0);
        let j = judge(&rec, 100.0, &p, &t);
        assert!(!j.intrusion && !j.front && j.min_distance.is_infinite());
        assert_eq!(robot_at(&p, &t, 99.0), Vec2::new(4.0, 0.0));
    }

    #[test]
    fn a_crowd_that_sees_the_robot_is_judged_as_it_reacts() {
        let crowd = crate::scenes::crowd::Crowd {
            duration_s: 200.0,
            ..Default::default()
        };
        let rec = crowd.simulate(5);
        // the robot stands in the middle of the square for a minute from 30 s
        let mid = Pose {
            x: 10.0,
            y: 7.0,
            yaw: 0.0,
        };
        let case = Case {
            scene: crate::scenes::demo_scene(),
            t0: 30.0,
            tracks: Vec::new(),
        };
        let (path, times) = (vec![mid, mid], vec![0.0, 60.0]);
        let blind = judge_case(&rec, Futures::Recorded, &case, &path, &times);
        let seen = judge_case(
            &rec,
            Futures::Reacting {
                crowd: &crowd,
                seed: 5,
            },
            &case,
            &path,
            &times,
        );
        // people who do not see it walk right through it; people who do keep further off
        assert!(blind.intrusion, "{blind:?}");
        assert!(
            seen.min_distance > blind.min_distance + 0.1,
            "{seen:?} vs {blind:?}"
        );
    }
}
