//! Draws training episodes: a scene from one of the trained norms' generators and a start.

use rand::{Rng, rngs::StdRng};

use super::env::EnvScene;
use crate::lattice::State;
use crate::scenes::{NormData, SceneConfig, demo_scene, random_start};

/// Draws training episodes: a scene and a start. Each episode's scene comes from one of the
/// trained scenarios' generators (equally often); its reward reads every trained scenario's zone.
pub struct SceneSampler {
    pub cfg: SceneConfig,
    scenarios: Vec<&'static dyn NormData>,
    layers: Vec<&'static str>,
    demo: EnvScene,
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
        SceneSampler {
            cfg,
            demo: EnvScene::with_layers(demo_scene(), &layers).expect("the demo scene is valid"),
            scenarios,
            layers,
            demo_episodes: 0,
        }
    }

    /// The next episode's scene and start.
    pub fn sample(&mut self, rng: &mut StdRng) -> (EnvScene, State) {
        // the paper's demo is a queue scene: drawn only when the queue is trained on
        let queue = self.layers.contains(&crate::scenario::queue::NAME);
        if queue && rng.random_bool(self.cfg.demo_fraction / self.scenarios.len() as f64) {
            self.demo_episodes += 1;
            let start = if self.demo_episodes <= self.cfg.demo_fixed_start_episodes {
                self.demo.start_state()
            } else {
                random_start(rng, &self.demo, self.cfg.near_start_prob, self.cfg.near_m)
                    .unwrap_or_else(|| self.demo.start_state())
            };
            return (self.demo.clone(), start);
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
