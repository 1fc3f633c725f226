//! Draws training episodes: a scene from one of the trained norms' generators and a start;
//! with `scenes.moving`, scenes whose people move (at constant velocity, or a simulated crowd).

use rand::{Rng, rngs::StdRng};

use super::env::EnvScene;
use crate::lattice::{State, heading_of};
use crate::predict::ConstantVelocity;
use crate::scenes::crowd::Crowd;
use crate::scenes::recorded::{self, CaseSpec, Recording, Split, Truth};
use crate::scenes::{NormData, SceneConfig, random_start};

/// Draws training episodes: a scene and a start. Each episode's scene comes from one of the
/// trained scenarios' generators (equally often); its reward reads every trained scenario's zone.
pub struct SceneSampler {
    pub cfg: SceneConfig,
    scenarios: Vec<&'static dyn NormData>,
    /// The registered norms the run does not train on, whose scenes `scenes.other_norms` draws.
    others: Vec<&'static dyn NormData>,
    layers: Vec<&'static str>,
    /// The fixed scene a trained norm offers (the queue's: the paper's demo), if any.
    demo: Option<EnvScene>,
    demo_episodes: u64,
    /// The simulated crowds moving episodes cut frames from (made at the first one).
    crowds: Vec<Recording>,
}

impl SceneSampler {
    /// The queue's sampler (the paper's scenario).
    pub fn new(cfg: SceneConfig) -> Self {
        SceneSampler::for_scenarios(cfg, &[crate::scenario::queue::NAME])
    }

    /// A sampler over the named scenarios (registered ones; unknown names are skipped).
    pub fn for_scenarios(cfg: SceneConfig, names: &[&str]) -> Self {
        let scenarios: Vec<&'static dyn NormData> = names
            .iter()
            .filter_map(|n| crate::scenes::by_name(n))
            .collect();
        let layers: Vec<&'static str> = scenarios.iter().map(|s| s.rule().name()).collect();
        let others = crate::scenes::all()
            .iter()
            .copied()
            .filter(|d| !layers.contains(&d.rule().name()))
            .collect();
        let demo = scenarios.iter().find_map(|d| d.fixed_scene()).map(|scene| {
            EnvScene::with_layers(scene, &layers).expect("a norm's fixed scene is valid")
        });
        SceneSampler {
            cfg,
            demo,
            scenarios,
            others,
            layers,
            demo_episodes: 0,
            crowds: Vec::new(),
        }
    }

    /// The next episode's scene and start.
    pub fn sample(&mut self, rng: &mut StdRng) -> (EnvScene, State) {
        // a norm's fixed scene (the queue's demo) is drawn only when that norm is trained on
        if let Some(demo) = &self.demo
            && rng.random_bool(self.cfg.demo_fraction / self.scenarios.len() as f64)
        {
            self.demo_episodes += 1;
            let start = if self.demo_episodes <= self.cfg.demo_fixed_start_episodes {
                demo.start_state()
            } else {
                random_start(rng, demo, self.cfg.near_start_prob, self.cfg.near_m)
                    .unwrap_or_else(|| demo.start_state())
            };
            return (demo.clone(), start);
        }
        loop {
            // one scenario draws nothing here, so a queue run's random stream is what it was
            // before scenarios were plugins (the shipped model's bytes are reproducible)
            let scenario = match self.scenarios.len() {
                1 => self.scenarios[0],
                n => self.scenarios[rng.random_range(0..n)],
            };
            // a scene of a norm not trained on, judged by the trained norms' zones (nothing is
            // drawn at share 0, so the shipped models' streams are what they were)
            let other = self.cfg.other_norms > 0.0
                && !self.others.is_empty()
                && rng.random_bool(self.cfg.other_norms);
            let scenario = match other {
                true => self.others[rng.random_range(0..self.others.len())],
                false => scenario,
            };
            let m = &self.cfg.moving;
            // nothing is drawn for a frozen run, so its random stream is what it was before
            // people moved (the shipped models' bytes are reproducible)
            let moving = !other
                && m.share > 0.0
                && scenario.rule().name() == crate::scenario::walkers::NAME
                && rng.random_bool(m.share);
            if moving && rng.random_bool(m.crowd_share) {
                if let Some(episode) = self.crowd_episode(rng) {
                    return episode;
                }
                continue;
            }
            let scene = scenario.random_scene(rng, &self.cfg);
            // people standing about who are not of the scene's norm (drawn only when asked for)
            let scene = match moving {
                true => scene,
                false => {
                    let own = [scenario.rule().name()];
                    let scene = self.cfg.clutter.apply(rng, scene, &own);
                    self.cfg.crowd.apply(rng, scene, &own)
                }
            };
            let env = if moving {
                EnvScene::moving(
                    scene,
                    &self.layers,
                    &ConstantVelocity,
                    m.clock(),
                    m.slice_s,
                    m.horizon_s,
                )
            } else {
                EnvScene::with_layers(scene, &self.layers)
            };
            let Ok(env) = env else {
                continue;
            };
            if let Some(start) = random_start(rng, &env, self.cfg.near_start_prob, self.cfg.near_m)
            {
                return (env, start);
            }
        }
    }

    /// A frame of a simulated crowd cut as the recorded-people cases are (a walker who will be
    /// near the straight line from the start to the goal 1–3 s later), its people moving as the
    /// simulation has them; `None` when the cut or the scene fails (the caller draws again).
    fn crowd_episode(&mut self, rng: &mut StdRng) -> Option<(EnvScene, State)> {
        let m = &self.cfg.moving;
        if self.crowds.is_empty() {
            let seeds: Vec<u64> = (0..m.crowds).map(|_| rng.random()).collect();
            self.crowds = seeds
                .iter()
                .map(|&s| Crowd::default().simulate(s))
                .collect();
        }
        let rec = &self.crowds[rng.random_range(0..self.crowds.len())];
        let spec = CaseSpec {
            cases: 1,
            seed: rng.random(),
            split: if rng.random_bool(0.5) {
                Split::Dev
            } else {
                Split::Test
            },
            resolution: m.crowd_resolutions[rng.random_range(0..m.crowd_resolutions.len())],
            min_people: 3,
        };
        let case = recorded::cases(rec, &spec).pop()?;
        let truth = Truth {
            rec,
            t0: case.t0,
            tracks: case.tracks.clone(),
        };
        let start = case.scene.start;
        let env = EnvScene::moving(
            case.scene,
            &self.layers,
            &truth,
            m.clock(),
            m.slice_s,
            m.horizon_s,
        )
        .ok()?;
        let geo = env.grid.geometry;
        let (i, j) = geo.cell_at(start.x, start.y)?;
        let s = State {
            i,
            j,
            h: heading_of(start.yaw),
        };
        // the case's own start, as evaluation has it, unless the zone already covers it
        let s = if env.is_free(i, j) && !env.in_zone(s) && (i, j) != env.goal_cell {
            s
        } else {
            random_start(rng, &env, self.cfg.near_start_prob, self.cfg.near_m)?
        };
        Some((env, s))
    }
}
