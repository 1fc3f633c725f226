//! People who move, as data: recorded pedestrian tracks (the ETH/UCY benchmark's `frame id x y`
//! files) or simulated ones (`super::crowd`), and the evaluation cases cut from them — a frame's
//! people with the velocities a tracker would estimate, a start and a goal whose straight line
//! passes near where a walker will really be, and everyone's true future to judge a path by.

use std::collections::BTreeMap;
use std::path::Path;

use rand::{Rng, SeedableRng, rngs::StdRng};

use crate::geometry::Vec2;
use crate::predict::Predictor;
use crate::scene::{Goal, MapSpec, Origin, Person, Pose, Scene};

/// The benchmark's time between rows of one person (10 frames), seconds.
pub const BENCHMARK_STEP_S: f64 = 0.4;

/// One person's track without breaks: times (s, rising) and positions.
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    pub id: String,
    pub t: Vec<f64>,
    pub p: Vec<Vec2>,
}

impl Track {
    /// Where the person is at `t` (linear between rows), if the track covers it.
    pub fn at(&self, t: f64) -> Option<Vec2> {
        let (first, last) = (*self.t.first()?, *self.t.last()?);
        if t < first - 1e-9 || t > last + 1e-9 {
            return None;
        }
        let k = self
            .t
            .partition_point(|&x| x <= t)
            .clamp(1, self.t.len().max(2) - 1);
        if self.t.len() == 1 {
            return Some(self.p[0]);
        }
        let (t0, t1) = (self.t[k - 1], self.t[k]);
        let u = ((t - t0) / (t1 - t0)).clamp(0.0, 1.0);
        Some(self.p[k - 1] + (self.p[k] - self.p[k - 1]) * u)
    }

    /// The velocity a tracker would estimate at `t`: from the position one `step` earlier
    /// (never from the future); zero for a track that only begins.
    pub fn velocity_at(&self, t: f64, step: f64) -> Option<Vec2> {
        let now = self.at(t)?;
        Some(match self.at(t - step) {
            Some(before) => (now - before) / step,
            None => Vec2::zeros(),
        })
    }
}

/// People's tracks over one recording (or simulation).
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    pub name: String,
    /// Time between rows, seconds.
    pub step_s: f64,
    pub tracks: Vec<Track>,
}

impl Recording {
    /// Reads a `frame id x y` file (tabs or spaces): rows without exactly four numbers are
    /// skipped (the ETH file has one), a gap over one step in an id's rows starts a new track.
    /// Frames are converted to seconds at `step_s` per 10 frames, the benchmark's convention.
    pub fn load(path: &Path, step_s: f64) -> Result<Recording, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        let mut rows: BTreeMap<String, Vec<(f64, Vec2)>> = BTreeMap::new();
        for line in text.lines() {
            let f: Vec<&str> = line.split_whitespace().collect();
            let nums: Option<Vec<f64>> = (f.len() == 4)
                .then(|| f.iter().map(|x| x.parse::<f64>().ok()).collect())
                .flatten();
            let Some(n) = nums.filter(|n| n.iter().all(|v| v.is_finite())) else {
                continue;
            };
            let t = n[0] / 10.0 * step_s;
            rows.entry(format!("{}", n[1]))
                .or_default()
                .push((t, Vec2::new(n[2], n[3])));
        }
        if rows.is_empty() {
            return Err(format!("{}: no `frame id x y` rows", path.display()));
        }
        let mut tracks = Vec::new();
        for (id, mut r) in rows {
            r.sort_by(|a, b| a.0.total_cmp(&b.0));
            let mut cur = Track {
                id: id.clone(),
                t: Vec::new(),
                p: Vec::new(),
            };
            for (t, p) in r {
                if let Some(&last) = cur.t.last()
                    && t - last > step_s * 1.5
                {
                    tracks.push(std::mem::replace(
                        &mut cur,
                        Track {
                            id: id.clone(),
                            t: Vec::new(),
                            p: Vec::new(),
                        },
                    ));
                }
                cur.t.push(t);
                cur.p.push(p);
            }
            tracks.push(cur);
        }
        let name = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        Ok(Recording {
            name,
            step_s,
            tracks,
        })
    }

    /// Every row's time, once, rising.
    pub fn frames(&self) -> Vec<f64> {
        let mut t: Vec<f64> = self
            .tracks
            .iter()
            .flat_map(|k| k.t.iter().copied())
            .collect();
        t.sort_by(f64::total_cmp);
        t.dedup_by(|a, b| (*a - *b).abs() < 1e-6);
        t
    }

    /// The people in view at `t`, as a tracker reports them: position, velocity from the row
    /// before, facing their velocity (or +x standing); with the index of their track.
    pub fn people_at(&self, t: f64) -> Vec<(usize, Person)> {
        self.tracks
            .iter()
            .enumerate()
            .filter_map(|(k, tr)| {
                let p = tr.at(t)?;
                let v = tr.velocity_at(t, self.step_s)?;
                let yaw = if v.norm() > 1e-9 { v.y.atan2(v.x) } else { 0.0 };
                Some((
                    k,
                    Person {
                        x: p.x,
                        y: p.y,
                        yaw,
                        vx: v.x,
                        vy: v.y,
                        id: Some(tr.id.clone()),
                    },
                ))
            })
            .collect()
    }

    /// The median walking speed over every pair of consecutive rows, m/s (a check on `step_s`).
    pub fn median_speed(&self) -> f64 {
        let mut v: Vec<f64> = self
            .tracks
            .iter()
            .flat_map(|tr| {
                tr.p.windows(2)
                    .zip(tr.t.windows(2))
                    .map(|(p, t)| (p[1] - p[0]).norm() / (t[1] - t[0]))
                    .collect::<Vec<_>>()
            })
            .collect();
        v.sort_by(f64::total_cmp);
        v.get(v.len() / 2).copied().unwrap_or(0.0)
    }

    /// The box every track stays in.
    pub fn bounds(&self) -> (Vec2, Vec2) {
        let mut lo = Vec2::new(f64::INFINITY, f64::INFINITY);
        let mut hi = -lo;
        for p in self.tracks.iter().flat_map(|t| &t.p) {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        (lo, hi)
    }
}

/// Which part of a recording a case comes from: tuning looks at the first half of its time
/// only, reports at the second.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Split {
    Dev,
    Test,
}

impl Split {
    pub fn parse(s: &str) -> Result<Split, String> {
        match s {
            "dev" => Ok(Split::Dev),
            "test" => Ok(Split::Test),
            _ => Err(format!("unknown split {s:?} (dev, test)")),
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Split::Dev => "dev",
            Split::Test => "test",
        }
    }
}

/// One evaluation case: a scene at a frame and the recording's truth after it.
#[derive(Debug, Clone)]
pub struct Case {
    pub scene: Scene,
    /// The recording's time of the scene, seconds.
    pub t0: f64,
    /// Each scene person's track (index into the recording's tracks).
    pub tracks: Vec<usize>,
}

/// How cases are cut.
#[derive(Debug, Clone, Copy)]
pub struct CaseSpec {
    pub cases: usize,
    pub seed: u64,
    pub split: Split,
    /// Cell size of the free map around the recording, metres.
    pub resolution: f64,
    /// Fewest people in view at the frame.
    pub min_people: usize,
}

impl Default for CaseSpec {
    fn default() -> Self {
        CaseSpec {
            cases: 100,
            seed: 1,
            split: Split::Test,
            resolution: 0.1,
            min_people: 3,
        }
    }
}

/// Margin of free map around everything the recording covers, metres.
const MAP_MARGIN_M: f64 = 2.0;

/// Cuts seeded cases from a recording: a frame with at least `min_people` in view (of the
/// split's half of the recording), one of them walking, where they will really be 1–3 s later,
/// and a straight line for the robot passing within 1.5 m of that point — the start 1–4 m
/// before it, the goal 3–6 m beyond — with start and goal on the map and clear of everyone in
/// view (1 m from the start, 0.5 m from the goal).
pub fn cases(rec: &Recording, spec: &CaseSpec) -> Vec<Case> {
    let frames = rec.frames();
    let half = frames.len() / 2;
    let pool: Vec<f64> = match spec.split {
        Split::Dev => frames[..half].to_vec(),
        Split::Test => frames[half..].to_vec(),
    };
    let (lo, hi) = rec.bounds();
    let lo = lo - Vec2::new(MAP_MARGIN_M, MAP_MARGIN_M);
    let hi = hi + Vec2::new(MAP_MARGIN_M, MAP_MARGIN_M);
    let r = spec.resolution;
    let map = MapSpec {
        width: ((hi.x - lo.x) / r).ceil() as u32,
        height: ((hi.y - lo.y) / r).ceil() as u32,
        resolution: r,
        origin: Origin::at(lo.x, lo.y),
        data: None,
    };
    let inside =
        |p: Vec2| p.x > lo.x + 0.5 && p.y > lo.y + 0.5 && p.x < hi.x - 0.5 && p.y < hi.y - 0.5;
    let mut rng = StdRng::seed_from_u64(spec.seed);
    let mut out = Vec::new();
    let mut tries = 0;
    while out.len() < spec.cases && tries < spec.cases * 200 && !pool.is_empty() {
        tries += 1;
        let t0 = pool[rng.random_range(0..pool.len())];
        let seen = rec.people_at(t0);
        if seen.len() < spec.min_people {
            continue;
        }
        let walkers: Vec<&(usize, Person)> = seen.iter().filter(|(_, p)| p.is_walking()).collect();
        if walkers.is_empty() {
            continue;
        }
        let (k, _) = walkers[rng.random_range(0..walkers.len())];
        let tau = rng.random_range(1.0..3.0);
        let Some(q) = rec.tracks[*k].at(t0 + tau) else {
            continue;
        };
        let theta: f64 = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
        let u = Vec2::new(theta.cos(), theta.sin());
        let n = Vec2::new(-u.y, u.x);
        let mid = q + n * rng.random_range(-1.5..1.5);
        let start = mid - u * rng.random_range(1.0..4.0);
        let goal = mid + u * rng.random_range(3.0..6.0);
        let clear = |p: Vec2, d: f64| seen.iter().all(|(_, s)| (s.position() - p).norm() > d);
        if !inside(start) || !inside(goal) || !clear(start, 1.0) || !clear(goal, 0.5) {
            continue;
        }
        out.push(Case {
            scene: Scene {
                map: map.clone(),
                start: Pose {
                    x: start.x,
                    y: start.y,
                    yaw: theta,
                },
                goal: Goal {
                    x: goal.x,
                    y: goal.y,
                    yaw: None,
                },
                people: seen.iter().map(|(_, p)| p.clone()).collect(),
                allow_unknown: true,
            },
            t0,
            tracks: seen.iter().map(|(k, _)| *k).collect(),
        });
    }
    out
}

/// The recording's truth as a predictor, for the clairvoyant bound only: each person of a
/// case's scene is where their track really is (and moves at its real velocity).
pub struct Truth<'a> {
    pub rec: &'a Recording,
    pub t0: f64,
    /// The track of each person of the scene the planner is given, in order.
    pub tracks: Vec<usize>,
}

impl Predictor for Truth<'_> {
    fn predict(&self, people: &[Person], t: f64) -> Vec<Option<Person>> {
        people
            .iter()
            .zip(&self.tracks)
            .map(|(p, &k)| {
                let tr = &self.rec.tracks[k];
                let at = tr.at(self.t0 + t)?;
                let v = tr.velocity_at(self.t0 + t, self.rec.step_s)?;
                Some(Person {
                    x: at.x,
                    y: at.y,
                    vx: v.x,
                    vy: v.y,
                    ..p.clone()
                })
            })
            .collect()
    }

    fn name(&self) -> &'static str {
        "recorded_truth"
    }
}

/// Everyone the recording has in view at any time in `[t0, t0 + horizon]`, as the clairvoyant
/// is given them: at their first position in that window with their mean velocity over it
/// (so that anyone who moves counts as walking), with their tracks.
pub fn everyone_within(rec: &Recording, t0: f64, horizon: f64) -> (Vec<Person>, Vec<usize>) {
    let mut people = Vec::new();
    let mut tracks = Vec::new();
    for (k, tr) in rec.tracks.iter().enumerate() {
        let (Some(&first), Some(&last)) = (tr.t.first(), tr.t.last()) else {
            continue;
        };
        let a = first.max(t0);
        let b = last.min(t0 + horizon);
        if a > b {
            continue;
        }
        let (pa, pb) = (tr.at(a).expect("covered"), tr.at(b).expect("covered"));
        let v = if b > a {
            (pb - pa) / (b - a)
        } else {
            Vec2::zeros()
        };
        people.push(Person {
            x: pa.x,
            y: pa.y,
            yaw: v.y.atan2(v.x),
            vx: v.x,
            vy: v.y,
            id: Some(tr.id.clone()),
        });
        tracks.push(k);
    }
    (people, tracks)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rec(name: &str) -> Recording {
        let dir = std::env::temp_dir().join(format!("hplsv-rec-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("toy.txt");
        // id 1 walks +x at 1 m/s (0.4 m per 10 frames), with a break after frame 40; id 2
        // stands; a five-field line is skipped
        let mut s = String::new();
        for fr in [0, 10, 20, 30, 40, 80, 90] {
            s.push_str(&format!("{fr}\t1.0\t{}\t0.0\n", fr as f64 * 0.04));
        }
        for fr in [0, 10, 20] {
            s.push_str(&format!("{fr}\t2.0\t5.0\t5.0\n"));
        }
        s.push_str("10 12.0 8.9 888.42 7.42\n");
        std::fs::write(&f, s).unwrap();
        Recording::load(&f, BENCHMARK_STEP_S).unwrap()
    }

    #[test]
    fn tracks_break_at_gaps_interpolate_and_estimate_velocity_from_the_past() {
        let r = rec("gaps");
        assert_eq!(r.tracks.len(), 3, "{:?}", r.tracks);
        let walk = &r.tracks[0];
        assert_eq!(walk.t.len(), 5);
        let p = walk.at(0.6).unwrap();
        assert!((p.x - 0.6).abs() < 1e-9 && p.y == 0.0);
        assert!(walk.at(2.0).is_none());
        assert_eq!(walk.velocity_at(0.0, 0.4), Some(Vec2::zeros()));
        let v = walk.velocity_at(1.2, 0.4).unwrap();
        assert!((v.x - 1.0).abs() < 1e-9);
        assert!((r.median_speed() - 1.0).abs() < 1e-9);
        let seen = r.people_at(0.8);
        assert_eq!(seen.len(), 2);
        assert!(seen[0].1.is_walking() && !seen[1].1.is_walking());
    }

    #[test]
    fn the_truth_predicts_the_recorded_future_and_drops_whoever_left() {
        let r = rec("truth");
        let seen = r.people_at(0.4);
        let people: Vec<Person> = seen.iter().map(|(_, p)| p.clone()).collect();
        let truth = Truth {
            rec: &r,
            t0: 0.4,
            tracks: seen.iter().map(|(k, _)| *k).collect(),
        };
        let at = truth.predict(&people, 0.8);
        assert!((at[0].as_ref().unwrap().x - 1.2).abs() < 1e-9);
        // the standing person's track ends at 0.8 s
        assert!(at[1].is_none());
        let (all, _) = everyone_within(&r, 0.0, 10.0);
        assert_eq!(all.len(), 3);
    }
}
