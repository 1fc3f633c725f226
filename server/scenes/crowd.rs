//! A crowd that reacts: the social force model (Helbing & Molnár 1995, with the anisotropic
//! repulsion of Helbing, Farkas & Vicsek 2000) generating walkers who cross, overtake and walk
//! in groups through an open square, seeded. It gives training and evaluation scenes people
//! who move as people do, and — with a robot passed in — people who step aside for it, so a
//! path can be judged against futures that answer to it.

use rand::{Rng, SeedableRng, rngs::StdRng};

use super::recorded::{Recording, Track};
use crate::geometry::Vec2;

/// The simulator's knobs; the defaults are the model's published ones where it has them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crowd {
    /// Side lengths of the square people cross, metres.
    pub size: (f64, f64),
    /// Seconds simulated.
    pub duration_s: f64,
    /// Integration step, seconds.
    pub dt: f64,
    /// Seconds between recorded rows (as a recording's).
    pub row_s: f64,
    /// New groups per second, over all four sides.
    pub arrivals_per_s: f64,
    /// Desired speed: mean and spread (normal, clipped to 0.5–1.9 m/s).
    pub speed: (f64, f64),
    /// Relaxation time towards the desired velocity, seconds.
    pub tau_s: f64,
    /// Repulsion strength (m/s²) and range (m) between people.
    pub repulsion: (f64, f64),
    /// Anisotropy: the weight of what is behind a person (1: all round).
    pub lambda: f64,
    /// A body's radius, metres.
    pub radius: f64,
    /// Share of arrivals that are groups of 2–3 walking together.
    pub group_share: f64,
    /// The robot's radius as people keep away from it, metres.
    pub robot_radius: f64,
}

impl Default for Crowd {
    fn default() -> Self {
        Crowd {
            size: (20.0, 14.0),
            duration_s: 300.0,
            dt: 0.05,
            row_s: 0.4,
            arrivals_per_s: 0.35,
            speed: (1.2, 0.25),
            tau_s: 0.5,
            repulsion: (2.1, 0.3),
            lambda: 0.35,
            radius: 0.25,
            group_share: 0.35,
            robot_radius: 0.35,
        }
    }
}

#[derive(Debug, Clone)]
struct Agent {
    id: usize,
    p: Vec2,
    v: Vec2,
    goal: Vec2,
    v0: f64,
    group: Option<usize>,
    track: Track,
    active: bool,
}

/// A robot the crowd sees: where it is at a time (s), from a moment on.
pub struct RobotPath<'a> {
    pub from_s: f64,
    pub at: &'a dyn Fn(f64) -> Vec2,
}

impl Crowd {
    /// The crowd with nobody but itself to react to.
    pub fn simulate(&self, seed: u64) -> Recording {
        self.simulate_with(seed, None)
    }

    /// The crowd of `seed`, reacting from `robot.from_s` on to a robot that follows `robot.at`
    /// (as to a person). Before that moment it is exactly the crowd of `simulate(seed)`.
    pub fn simulate_with(&self, seed: u64, robot: Option<&RobotPath<'_>>) -> Recording {
        let mut rng = StdRng::seed_from_u64(seed);
        let (w, h) = self.size;
        let mut agents: Vec<Agent> = Vec::new();
        let mut groups = 0usize;
        let steps = (self.duration_s / self.dt).round() as usize;
        let row_every = (self.row_s / self.dt).round().max(1.0) as usize;
        let (a_rep, b_rep) = self.repulsion;
        for step in 0..=steps {
            let t = step as f64 * self.dt;
            // arrivals: the draws are made every step whatever happens, so the crowd of a seed
            // is the same with and without a robot until the robot appears
            let arrive = rng.random_bool((self.arrivals_per_s * self.dt).min(1.0));
            let side = rng.random_range(0..4u8);
            let along: f64 = rng.random_range(0.1..0.9);
            let across: f64 = rng.random_range(0.1..0.9);
            let size_draw: f64 = rng.random_range(0.0..1.0);
            let n_draw = rng.random_range(2..=3usize);
            let speed_draw: f64 = {
                // Box–Muller from two uniforms
                let (u1, u2): (f64, f64) =
                    (rng.random_range(1e-9..1.0), rng.random_range(0.0..1.0));
                (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
            };
            let jitter: [f64; 6] = std::array::from_fn(|_| rng.random_range(-0.5..0.5));
            if arrive {
                let (start, goal) = match side {
                    0 => (Vec2::new(0.0, along * h), Vec2::new(w, across * h)),
                    1 => (Vec2::new(w, along * h), Vec2::new(0.0, across * h)),
                    2 => (Vec2::new(along * w, 0.0), Vec2::new(across * w, h)),
                    _ => (Vec2::new(along * w, h), Vec2::new(across * w, 0.0)),
                };
                let n = if size_draw < self.group_share {
                    n_draw
                } else {
                    1
                };
                let group = (n > 1).then(|| {
                    groups += 1;
                    groups
                });
                let v0 = (self.speed.0 + self.speed.1 * speed_draw).clamp(0.5, 1.9);
                let dir = (goal - start).normalize();
                let side_dir = Vec2::new(-dir.y, dir.x);
                for k in 0..n {
                    let off =
                        side_dir * (k as f64 - (n - 1) as f64 / 2.0) * 0.7 + dir * jitter[k] * 0.4;
                    let id = agents.len();
                    agents.push(Agent {
                        id,
                        p: start + off,
                        v: dir * v0,
                        goal: goal + side_dir * jitter[k + 3],
                        v0,
                        group,
                        track: Track {
                            id: format!("{id}"),
                            t: Vec::new(),
                            p: Vec::new(),
                        },
                        active: true,
                    });
                }
            }
            let robot_now = robot.filter(|r| t >= r.from_s).map(|r| (r.at)(t));
            // forces on everyone, from positions at the start of the step
            let snapshot: Vec<(Vec2, Vec2, bool, Option<usize>)> = agents
                .iter()
                .map(|a| (a.p, a.v, a.active, a.group))
                .collect();
            for a in agents.iter_mut().filter(|a| a.active) {
                let e = (a.goal - a.p).try_normalize(1e-9).unwrap_or(Vec2::zeros());
                let mut f = (e * a.v0 - a.v) / self.tau_s;
                let heading = a.v.try_normalize(1e-9).unwrap_or(e);
                let push = |q: Vec2, reach: f64| {
                    let d = a.p - q;
                    let dist = d.norm().max(1e-6);
                    let n = d / dist;
                    let cos_phi = -n.dot(&heading);
                    let aniso = self.lambda + (1.0 - self.lambda) * (1.0 + cos_phi) / 2.0;
                    a_rep * ((reach - dist) / b_rep).exp() * aniso * n
                };
                let mut centre = Vec2::zeros();
                let mut mates = 0;
                for (k, &(q, _, active, g)) in snapshot.iter().enumerate() {
                    if k == a.id || !active {
                        continue;
                    }
                    if (q - a.p).norm() < 5.0 {
                        f += push(q, 2.0 * self.radius);
                    }
                    if g.is_some() && g == a.group {
                        centre += q;
                        mates += 1;
                    }
                }
                if let Some(r) = robot_now {
                    f += push(r, self.radius + self.robot_radius);
                }
                // a group keeps together: pulled towards its members' centre beyond 0.8 m
                if mates > 0 {
                    let c = centre / mates as f64 - a.p;
                    if c.norm() > 0.8 {
                        f += c * 1.0;
                    }
                }
                a.v += f * self.dt;
                let vmax = 1.3 * a.v0;
                if a.v.norm() > vmax {
                    a.v *= vmax / a.v.norm();
                }
            }
            for a in agents.iter_mut().filter(|a| a.active) {
                a.p += a.v * self.dt;
                if step % row_every == 0 {
                    a.track.t.push(t);
                    a.track.p.push(a.p);
                }
                let out = a.p.x < -1.0 || a.p.y < -1.0 || a.p.x > w + 1.0 || a.p.y > h + 1.0;
                if (a.goal - a.p).norm() < 0.5 || out {
                    a.active = false;
                }
            }
        }
        Recording {
            name: "crowd".into(),
            step_s: self.row_s,
            tracks: agents
                .into_iter()
                .map(|a| a.track)
                .filter(|t| t.t.len() >= 2)
                .collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_crowd_is_seeded_walks_at_walking_pace_and_keeps_its_distance() {
        let c = Crowd {
            duration_s: 120.0,
            ..Crowd::default()
        };
        let a = c.simulate(3);
        assert_eq!(a, c.simulate(3));
        assert_ne!(a, c.simulate(4));
        assert!(a.tracks.len() >= 20, "{}", a.tracks.len());
        let v = a.median_speed();
        assert!((0.8..1.6).contains(&v), "median speed {v}");
        // people rarely overlap: the closest pair at any row stays apart nearly always
        let mut rows = 0;
        let mut overlaps = 0;
        for t in a.frames() {
            let here: Vec<Vec2> = a.tracks.iter().filter_map(|tr| tr.at(t)).collect();
            for i in 0..here.len() {
                for j in i + 1..here.len() {
                    rows += 1;
                    overlaps += ((here[i] - here[j]).norm() < 0.3) as usize;
                }
            }
        }
        assert!(rows > 0 && overlaps * 100 < rows, "{overlaps} of {rows}");
    }

    #[test]
    fn people_step_aside_for_a_robot_in_their_way() {
        let c = Crowd {
            duration_s: 200.0,
            ..Crowd::default()
        };
        let alone = c.simulate(5);
        // a robot standing in the middle of the square from 30 s on
        let mid = Vec2::new(10.0, 7.0);
        let at = move |_t: f64| mid;
        let robot = RobotPath {
            from_s: 30.0,
            at: &at,
        };
        let with = c.simulate_with(5, Some(&robot));
        // identical until the robot appears
        for (x, y) in alone.tracks.iter().zip(&with.tracks) {
            for (k, &t) in x.t.iter().enumerate() {
                if t < 30.0 && k < y.t.len() {
                    assert_eq!(x.p[k], y.p[k]);
                }
            }
        }
        // and afterwards fewer than half as many pass within 0.5 m of where it stands
        let within = |r: &Recording, d: f64| {
            r.tracks
                .iter()
                .flat_map(|tr| tr.t.iter().zip(&tr.p))
                .filter(|(t, p)| **t > 31.0 && (*p - mid).norm() < d)
                .count()
        };
        let (a, b) = (within(&alone, 0.5), within(&with, 0.5));
        assert!(
            a >= 5 && b * 2 <= a,
            "within 0.5 m: {a} rows alone, {b} with the robot"
        );
    }
}
