//! Draws training episodes: a scene from one of the trained norms' generators and a start.

use rand::{Rng, rngs::StdRng};

use super::env::EnvScene;
use crate::lattice::State;
use crate::scenes::{NormData, SceneConfig, random_start};

/// Draws training episodes: a scene and a start. Each episode's scene comes from one of the
/// trained scenarios' generators (equally often); its reward reads every trained scenario's zone.
pub struct SceneSampler {
    pub cfg: SceneConfig,
    scenarios: Vec<&'static dyn NormData>,
    layers: Vec<&'static str>,
    /// The fixed scene a trained norm offers (the queue's: the paper's demo), if any.
    demo: Option<EnvScene>,
    demo_episodes: u64,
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
        let demo = scenarios.iter().find_map(|d| d.fixed_scene()).map(|scene| {
            EnvScene::with_layers(scene, &layers).expect("a norm's fixed scene is valid")
        });
        SceneSampler {
            cfg,
            demo,
            scenarios,
            layers,
            demo_episodes: 0,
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
            let scene = scenario.random_scene(rng, &self.cfg);
            let Ok(env) = EnvScene::with_layers(scene, &self.layers) else {
                continue;
            };
            if let Some(start) = random_start(rng, &env, self.cfg.near_start_prob, self.cfg.near_m)
            {
                return (env, start);
            }
        }
    }
}
