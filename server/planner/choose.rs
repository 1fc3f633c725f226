//! Step 3 of a plan: which social costs it adds — the planner's knobs, checked, and the parts
//! to combine: one oracle per layer, the proxemic layer, or hplsv with each scenario's default
//! model (or the one named).

use std::sync::Arc;

use super::{
    DEFAULT_W_ORACLE, DEFAULT_W_PROXEMIC, PlanError, PlanRequest, PlanService, PlannerKind, knob,
};
use crate::model::{Model, ModelError};
use crate::scenario::Layers;
use crate::social::CostProvider;
use crate::social::hplsv::Hplsv;
use crate::social::oracle::Oracle;
use crate::social::proxemic::{Proxemic, ProxemicParams};

/// The planner knobs of a request, checked.
pub(super) struct Knobs {
    pub w: Option<f64>,
    pub k_thresh: Option<f64>,
    pub k_s: Option<f64>,
    pub c_floor: Option<f64>,
    pub social_resolution: Option<f64>,
    proxemic: ProxemicParams,
}

/// One social cost a plan adds: a provider and the layers it prices (`None`: all of them,
/// as one — proxemic reads people, not layers).
pub(super) struct Part {
    pub provider: Box<dyn CostProvider>,
    pub layers: Option<Vec<usize>>,
}

pub(super) struct Chosen {
    /// The costs to combine (max per transition); empty for plain A*.
    pub parts: Vec<Part>,
    /// hplsv's: the scenarios judged whose norm no model prices (no default model covers
    /// them), said in the response rather than skipped silently.
    pub unpriced: Vec<String>,
    pub models: Vec<Arc<Model>>,
    pub w: f64,
    pub k_thresh: Option<f64>,
    /// hplsv's noise floor of the learned cost; `None` for the other planners.
    pub c_floor: Option<f64>,
    /// The resolution hplsv's learned layers are computed at; `None` for the other planners.
    pub social_resolution: Option<f64>,
    /// The social heuristic's threshold a space-time search uses when the request names none:
    /// its tables change with time, so no per-cell floor can guide it (the cards' for hplsv).
    pub timed_k_thresh: Option<f64>,
}

impl PlanService {
    /// Checks the planner knobs before any work is done.
    pub(super) fn knobs(&self, req: &PlanRequest) -> Result<Knobs, PlanError> {
        let p = &req.params;
        // every knob is checked whichever planner reads it: a bad value is an error, not
        // something that waits to bite when the planner changes
        Ok(Knobs {
            w: knob::w.checked(p.w)?,
            k_thresh: knob::k_thresh.checked(p.k_thresh)?,
            k_s: knob::k_s.checked(p.k_s)?,
            c_floor: knob::c_floor.checked(p.c_floor)?,
            social_resolution: knob::social_resolution.checked(p.social_resolution)?,
            proxemic: ProxemicParams {
                amplitude: knob::proxemic_amplitude.number(p.proxemic_amplitude)?,
                covariance: knob::proxemic_covariance.number(p.proxemic_covariance)?,
                cutoff: knob::proxemic_cutoff.number(p.proxemic_cutoff)?,
                factor: knob::proxemic_factor.number(p.proxemic_factor)?,
            },
        })
    }

    fn model(&self, id: Option<&str>) -> Result<Arc<Model>, PlanError> {
        let model = match id {
            Some(id) => self
                .registry
                .get(id)
                .ok_or_else(|| PlanError::UnknownModel(id.to_string()))?,
            None => self.registry.default_model().ok_or(PlanError::NoModel)?,
        };
        if !model.is_available() {
            let why = self
                .registry
                .runtime()
                .unavailable_reason()
                .unwrap_or("the model has no session")
                .to_string();
            return Err(PlanError::Model(ModelError::RuntimeUnavailable(why)));
        }
        Ok(model)
    }

    /// The costs a planner adds for a scene read into `layers`. hplsv without a named model
    /// uses, for each scenario the request judges (present in the scene or not), that
    /// scenario's default model (one model that covers several scenarios prices them all), and
    /// the default model when no scenario has one.
    pub(super) fn choose(
        &self,
        req: &PlanRequest,
        knobs: &Knobs,
        layers: &Layers,
    ) -> Result<Chosen, PlanError> {
        let (w, k_thresh) = (knobs.w, knobs.k_thresh);
        Ok(match req.planner {
            PlannerKind::Astar => Chosen {
                parts: Vec::new(),
                unpriced: Vec::new(),
                models: Vec::new(),
                w: w.unwrap_or(0.0),
                k_thresh,
                c_floor: None,
                social_resolution: None,
                timed_k_thresh: None,
            },
            PlannerKind::Oracle => Chosen {
                // one part per layer: each layer's cost map is its own zone
                parts: (0..layers.layers.len())
                    .map(|k| Part {
                        provider: Box::new(Oracle),
                        layers: Some(vec![k]),
                    })
                    .collect(),
                unpriced: Vec::new(),
                models: Vec::new(),
                w: w.unwrap_or(DEFAULT_W_ORACLE),
                k_thresh,
                c_floor: None,
                social_resolution: None,
                timed_k_thresh: None,
            },
            PlannerKind::Proxemic => Chosen {
                parts: vec![Part {
                    provider: Box::new(Proxemic {
                        params: knobs.proxemic,
                    }),
                    layers: None,
                }],
                unpriced: Vec::new(),
                models: Vec::new(),
                w: w.unwrap_or(DEFAULT_W_PROXEMIC),
                k_thresh,
                c_floor: None,
                social_resolution: None,
                timed_k_thresh: None,
            },
            PlannerKind::Hplsv => {
                // (model, the layers it prices)
                let mut picked: Vec<(Arc<Model>, Option<Vec<usize>>)> = Vec::new();
                let mut unpriced = Vec::new();
                if let Some(id) = &req.model {
                    picked.push((self.model(Some(id))?, None));
                } else {
                    // every scenario the request judges is priced by its default model, present
                    // or not: the network decides where its norm applies (its cost is near 0
                    // where it does not) and no zone analysis chooses for it — the layers'
                    // analyses only count violations and name each layer's own cost map
                    for (k, layer) in layers.layers.iter().enumerate() {
                        let Some(id) = self.registry.default_for(layer.scenario()) else {
                            unpriced.push(layer.scenario().to_string());
                            continue;
                        };
                        let model = self.model(Some(&id))?;
                        match picked.iter_mut().find(|(m, _)| Arc::ptr_eq(m, &model)) {
                            Some((_, Some(ks))) => ks.push(k),
                            _ => picked.push((model, Some(vec![k]))),
                        }
                    }
                    if picked.is_empty() {
                        // no scenario has a default of its own: the first default model
                        // prices the whole scene
                        picked.push((self.model(None)?, None));
                        unpriced.clear();
                    }
                }
                let k_s = knobs.k_s;
                // one weight for the combined cost: the largest any card asks for, and the
                // lowest threshold, so that no layer is priced below what its model was tuned to
                let w =
                    w.unwrap_or_else(|| picked.iter().map(|(m, _)| m.card.w).fold(0.0, f64::max));
                // the lattice search reads whole layers and the floor of their cost (as the
                // oracle's); the cards' threshold of h_s serves the space-time search, and a
                // threshold the request names turns h_s on in place of the floor
                let cards_k_thresh = picked
                    .iter()
                    .map(|(m, _)| m.card.k_thresh)
                    .fold(f64::INFINITY, f64::min);
                // and the lowest floor, which removes the least of any model's cost
                let c_floor = knobs.c_floor.unwrap_or_else(|| {
                    picked
                        .iter()
                        .map(|(m, _)| m.card.c_floor)
                        .fold(f64::INFINITY, f64::min)
                });
                Chosen {
                    unpriced,
                    parts: picked
                        .iter()
                        .map(|(m, ks)| Part {
                            provider: Box::new(Hplsv::for_model(
                                m,
                                k_s.unwrap_or(m.card.k_s),
                                c_floor,
                            )),
                            layers: ks.clone(),
                        })
                        .collect(),
                    models: picked.into_iter().map(|(m, _)| m).collect(),
                    w,
                    k_thresh,
                    c_floor: Some(c_floor),
                    social_resolution: Some(
                        knobs
                            .social_resolution
                            .unwrap_or(super::DEFAULT_SOCIAL_RESOLUTION),
                    ),
                    timed_k_thresh: Some(k_thresh.unwrap_or(cards_k_thresh)),
                }
            }
        })
    }
}
