//! Stage 3 of a plan: which social costs it adds — the request's social knobs, checked, and
//! what its planner (`planners`) chooses for the scene's layers.

use std::sync::Arc;

use super::planners::{ChooseInput, SocialKnobs};
use super::{PlanError, PlanRequest, knob};
use crate::model::ModelRegistry;
use crate::scenario::Layers;
use crate::social::proxemic::ProxemicParams;

pub(super) use super::planners::Chosen;

/// Checks the social knobs before any work is done, every one whichever planner reads it.
pub(super) fn knobs(req: &PlanRequest) -> Result<SocialKnobs, PlanError> {
    let p = &req.params;
    Ok(SocialKnobs {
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

/// The costs the request's planner adds for a scene read into `layers`.
pub(super) fn choose(
    req: &PlanRequest,
    knobs: &SocialKnobs,
    layers: &Layers,
    models: &Arc<ModelRegistry>,
) -> Result<Chosen, PlanError> {
    let planner = req.planner.planner();
    planner.choose(&ChooseInput {
        req,
        knobs,
        own: req.params.scenarios.get(planner.name()),
        layers,
        models,
    })
}
