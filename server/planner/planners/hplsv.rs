//! hplsv, the paper's method: each norm priced by its default model's learned social value Q_s
//! (or one model named for them all), and how the plan combines them — max over the parts, w
//! from the largest card, k_thresh and c_floor from the smallest.

use std::sync::Arc;

use super::{ChooseInput, Chosen, Part, Planner};
use crate::model::{Model, ModelError, ModelRegistry};
use crate::planner::PlanError;
use crate::social::hplsv::Hplsv;

pub const NAME: &str = "hplsv";

/// The resolution hplsv's learned layer is computed at, metres (a map as coarse or coarser is
/// read at its own): a queue's members stand 0.5–1 m apart and a person's body is 0.5 m across,
/// so 0.2 m cells resolve a norm's zone while a plan's rows stay the same at 0.05 m as at 0.2 m
/// (docs/results.md, "The learned layer").
pub const DEFAULT_SOCIAL_RESOLUTION: f64 = 0.2;

pub struct HplsvPlanner;

impl Planner for HplsvPlanner {
    fn name(&self) -> &'static str {
        NAME
    }

    fn summary(&self) -> &'static str {
        "The learned social value Q_s of an ONNX model per norm (the paper's method)."
    }

    fn learned(&self) -> bool {
        true
    }

    /// Without a named model, each scenario the request judges (present in the scene or not)
    /// is priced by that scenario's default model (one model that covers several scenarios
    /// prices them all), and by the default model when no scenario has one.
    fn choose(&self, input: &ChooseInput<'_>) -> Result<Chosen, PlanError> {
        let (knobs, registry) = (input.knobs, input.models);
        // (model, the layers it prices)
        let mut picked: Vec<(Arc<Model>, Option<Vec<usize>>)> = Vec::new();
        let mut unpriced = Vec::new();
        if let Some(id) = &input.req.model {
            picked.push((model(registry, Some(id))?, None));
        } else {
            // every scenario the request judges is priced by its default model, present or
            // not: the network decides where its norm applies (its cost is near 0 where it does
            // not) and no zone analysis chooses for it — the layers' analyses only count
            // violations and name each layer's own cost map
            for (k, layer) in input.layers.layers.iter().enumerate() {
                let Some(id) = registry.default_for(layer.scenario()) else {
                    unpriced.push(layer.scenario().to_string());
                    continue;
                };
                let model = model(registry, Some(&id))?;
                match picked.iter_mut().find(|(m, _)| Arc::ptr_eq(m, &model)) {
                    Some((_, Some(ks))) => ks.push(k),
                    _ => picked.push((model, Some(vec![k]))),
                }
            }
            if picked.is_empty() {
                // no scenario has a default of its own: the first default model prices the
                // whole scene
                picked.push((model(registry, None)?, None));
                unpriced.clear();
            }
        }
        // one weight for the combined cost: the largest any card asks for, and the lowest
        // threshold, so that no layer is priced below what its model was tuned to
        let w = knobs
            .w
            .unwrap_or_else(|| picked.iter().map(|(m, _)| m.card.w).fold(0.0, f64::max));
        // the lattice search reads whole layers and the floor of their cost (as the oracle's);
        // the cards' threshold of h_s serves the space-time search, and a threshold the request
        // names turns h_s on in place of the floor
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
        Ok(Chosen {
            unpriced,
            parts: picked
                .iter()
                .map(|(m, ks)| Part {
                    provider: Box::new(Hplsv::for_model(
                        m,
                        knobs.k_s.unwrap_or(m.card.k_s),
                        c_floor,
                    )),
                    layers: ks.clone(),
                })
                .collect(),
            models: picked.into_iter().map(|(m, _)| m).collect(),
            w,
            k_thresh: knobs.k_thresh,
            c_floor: Some(c_floor),
            social_resolution: Some(knobs.social_resolution.unwrap_or(DEFAULT_SOCIAL_RESOLUTION)),
            timed_k_thresh: Some(knobs.k_thresh.unwrap_or(cards_k_thresh)),
        })
    }
}

/// The model `id` names, or the default one; a 503 when it cannot run here.
fn model(registry: &ModelRegistry, id: Option<&str>) -> Result<Arc<Model>, PlanError> {
    let model = match id {
        Some(id) => registry
            .get(id)
            .ok_or_else(|| PlanError::UnknownModel(id.to_string()))?,
        None => registry.default_model().ok_or(PlanError::NoModel)?,
    };
    if !model.is_available() {
        let why = registry
            .runtime()
            .unavailable_reason()
            .unwrap_or("the model has no session")
            .to_string();
        return Err(PlanError::Model(ModelError::RuntimeUnavailable(why)));
    }
    Ok(model)
}
