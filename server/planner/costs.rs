//! Stage 4 of a plan: each social cost's table, from the cache or prepared anew (a learned one
//! computed whole as a costmap layer, or filled where the search goes): `CostStore::prepare`
//! → `Prepared`. After the search, `keep` puts them back.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Instant;

use super::PlanError;
use super::cache::{CostCache, put_f64};
use super::choose::Chosen;
use super::scene::ReadScene;
use crate::cancel::Cancel;
use crate::scenario::{Layers, Zone};
use crate::social::lazy::LazyCosts;
use crate::social::{BuildInput, BuildLimits, CostProvider, LayerStats};

/// Stage 4's result: each part's table as the search will read it (from the cache or new) and
/// the cache key to put it back under.
pub(super) struct Prepared {
    /// Each part's table, with its cache key and whether it came from the cache.
    pub parts: Vec<(LazyCosts, (Vec<u8>, bool))>,
    /// Every part's table came from the cache.
    pub all_hit: bool,
    /// The farthest a person moved since a reused table was built.
    pub reused_within_m: Option<f64>,
    /// What the learned layers built for this plan took.
    pub built: LayerStats,
    pub ms: f64,
}

impl Prepared {
    /// No tables: what a plan whose time ran out while they were built searches with (its
    /// search ends at once, at its limit).
    pub(super) fn none() -> Prepared {
        Prepared {
            parts: Vec::new(),
            all_hit: false,
            reused_within_m: None,
            built: LayerStats::default(),
            ms: 0.0,
        }
    }
}

/// One part's table as `fetch` found it: the table, its cache key, how far the people moved
/// since it was built (a table reused within `reuse_within_m`), and whether it came from the cache.
struct Fetched {
    costs: LazyCosts,
    key: Vec<u8>,
    moved: Option<f64>,
    hit: bool,
    built: LayerStats,
}

/// The social cost tables of every plan: the cache they are kept in, and how a learned layer
/// may use the cores.
pub(super) struct CostStore {
    pub cache: Mutex<CostCache>,
    /// Plans computing now (the service's count): a plan running alone computes its learned
    /// layers on every core.
    pub running: Arc<AtomicUsize>,
    /// Whether a plan running alone computes its learned layers on every core.
    pub parallel_layers: bool,
    /// Most cells a social cost table may cover.
    pub max_social_cells: usize,
}

impl CostStore {
    /// Stage 4: every part's table as the search will read it, from the cache or prepared anew
    /// (a learned one is filled where the search goes, not here).
    pub(super) fn prepare(
        &self,
        chosen: &Chosen,
        scene: &ReadScene<'_>,
        reuse_within_m: Option<f64>,
        as_layer: bool,
        cancel: &Cancel,
    ) -> Result<Prepared, PlanError> {
        let t = Instant::now();
        // a learned part computed whole, as a costmap layer, at the chosen social resolution;
        // `None`: filled where the search goes (the space-time search's many time steps)
        let layer = chosen.social_resolution.filter(|_| as_layer);
        let mut built = LayerStats::default();
        let mut parts = Vec::with_capacity(chosen.parts.len());
        let mut reused_within_m: Option<f64> = None;
        let mut all_hit = true;
        for part in &chosen.parts {
            let sub;
            let layers = match &part.layers {
                Some(ks) => {
                    sub = scene.layers.subset(ks);
                    &sub
                }
                None => &scene.layers,
            };
            let f = self.fetch(
                part.provider.as_ref(),
                scene,
                layers,
                reuse_within_m,
                layer,
                cancel,
            )?;
            built += f.built;
            if let Some(m) = f.moved {
                reused_within_m = Some(reused_within_m.map_or(m, |r| r.max(m)));
            }
            all_hit &= f.hit;
            parts.push((f.costs, (f.key, f.hit)));
        }
        Ok(Prepared {
            all_hit: all_hit && !parts.is_empty(),
            parts,
            reused_within_m,
            built,
            ms: t.elapsed().as_secs_f64() * 1e3,
        })
    }

    /// One part's table and its cache key, from the cache or prepared; with `reuse_within_m`, a
    /// learned table cached for people that far from the scene's may stand in (its own key is
    /// returned, so the tiles it grows stay with the scene they were evaluated for), with how far
    /// they moved. The key is what the provider says it
    /// depends on, the geometry, the goal and the people, and — for the providers that read
    /// zones — the layers' parameters after defaults.
    fn fetch(
        &self,
        provider: &dyn CostProvider,
        scene: &ReadScene<'_>,
        layers: &Layers,
        reuse_within_m: Option<f64>,
        layer: Option<f64>,
        cancel: &Cancel,
    ) -> Result<Fetched, PlanError> {
        let (geo, goal_cell, input) = (&scene.geo, scene.goal_cell, scene.input());
        // obstacles are not part of the key: no provider reads them, so painting a wall reuses the map
        let mut key = Vec::with_capacity(128 + input.people.len() * 40);
        provider.cache_key(&mut key);
        key.push(0);
        // a layer's table (whole, at its social resolution) is not the tile-filled one
        match layer {
            Some(rs) => {
                key.push(b'L');
                put_f64(&mut key, rs);
            }
            None => key.push(b'T'),
        }
        key.extend_from_slice(&(geo.width as u64).to_le_bytes());
        key.extend_from_slice(&(geo.height as u64).to_le_bytes());
        for v in [
            geo.resolution,
            geo.origin.x,
            geo.origin.y,
            input.goal.x,
            input.goal.y,
        ] {
            put_f64(&mut key, v);
        }
        // the zones only key the tables that are built from them, each scenario saying what
        // its zone depends on
        if provider.reads_zone() {
            layers.cache_key(&mut key);
        }
        let people_at = key.len();
        for p in input.people {
            for v in [p.x, p.y, p.yaw, p.vx, p.vy] {
                put_f64(&mut key, v);
            }
        }
        {
            let mut cache = self.cache.lock().unwrap_or_else(|p| p.into_inner());
            if let Some(m) = cache.get(&key) {
                return Ok(Fetched {
                    costs: m,
                    key,
                    moved: None,
                    hit: true,
                    built: LayerStats::default(),
                });
            }
            // only a learned table is worth reusing: the others are rebuilt in microseconds, and
            // a zone's table must follow its zone
            if let Some(tol) = reuse_within_m
                && !provider.reads_zone()
                && let Some((m, k, moved)) = cache.near(&key[..people_at], input.people, tol)
            {
                return Ok(Fetched {
                    costs: m,
                    key: k,
                    moved: Some(moved),
                    hit: true,
                    built: LayerStats::default(),
                });
            }
        }
        let build = BuildInput {
            geometry: geo,
            goal: input.goal,
            goal_cell,
            people: input.people,
            social: layers,
            limits: BuildLimits {
                max_region_cells: self.max_social_cells,
                cancel: cancel.clone(),
            },
        };
        let (costs, built) = match layer {
            Some(rs) => {
                // every core while this plan is the only one running (and the service lets a
                // lone plan use them)
                let solo = self.parallel_layers && self.running.load(Ordering::Relaxed) <= 1;
                let (map, built) = provider.layer(&build, rs, solo)?;
                (LazyCosts::complete(map), built)
            }
            None => (provider.prepare(&build)?, LayerStats::default()),
        };
        Ok(Fetched {
            costs,
            key,
            moved: None,
            hit: false,
            built,
        })
    }
}
