//! Effect selection: which physical effects a scene calls for. An effect
//! that is off adds no coordinates and no terms.
//!
//! Each effect is either *inferred* from what the scene declares or *forced* on/off by the
//! scene's `[effects]` table. The rules live once, in [`decide`]; [`Effects::resolve`] keeps
//! the verdicts and [`Effects::report`] keeps the reasons too. Forced switches that
//! contradict the scene (thermal expansion without heat conduction, elasticity of a rigid
//! body, ...) are rejected by [`super::validate`]; `resolve` itself never fails and, for an
//! unvalidated scene, lets the physical prerequisite win.

use super::Scene;
use serde::{Deserialize, Serialize};

/// One physical effect a scene can switch.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Effect {
    Elasticity,
    HeatConduction,
    ThermalExpansion,
    ThermalInertiaCoupling,
    ThermoelasticHeating,
    StructuralDamping,
    Gravity,
}

impl Effect {
    /// Every effect, in the order of docs/scenes.md's `[effects]` table (and of reports).
    pub const ALL: [Effect; 7] = [
        Effect::Elasticity,
        Effect::HeatConduction,
        Effect::ThermalExpansion,
        Effect::ThermalInertiaCoupling,
        Effect::ThermoelasticHeating,
        Effect::StructuralDamping,
        Effect::Gravity,
    ];

    /// The key of this effect in the scene's `[effects]` table.
    pub fn name(self) -> &'static str {
        match self {
            Effect::Elasticity => "elasticity",
            Effect::HeatConduction => "heat_conduction",
            Effect::ThermalExpansion => "thermal_expansion",
            Effect::ThermalInertiaCoupling => "thermal_inertia_coupling",
            Effect::ThermoelasticHeating => "thermoelastic_heating",
            Effect::StructuralDamping => "structural_damping",
            Effect::Gravity => "gravity",
        }
    }

    /// The forced switch of this effect in `sw` (None: inferred).
    pub fn switch(self, sw: &super::EffectSwitches) -> Option<bool> {
        match self {
            Effect::Elasticity => sw.elasticity,
            Effect::HeatConduction => sw.heat_conduction,
            Effect::ThermalExpansion => sw.thermal_expansion,
            Effect::ThermalInertiaCoupling => sw.thermal_inertia_coupling,
            Effect::ThermoelasticHeating => sw.thermoelastic_heating,
            Effect::StructuralDamping => sw.structural_damping,
            Effect::Gravity => sw.gravity,
        }
    }
}

pub use crate::reduction::Effects;

/// Whether an effect's state was inferred from the scene or forced by `[effects]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EffectOrigin {
    Inferred,
    Forced,
}

/// One line of the effects report: the effect, on or off, inferred or forced, and why.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct EffectStatus {
    pub effect: Effect,
    pub on: bool,
    pub origin: EffectOrigin,
    /// Human-readable reason, e.g. "inferred: 1 thermal patch".
    pub reason: String,
}

impl std::fmt::Display for EffectStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:<26}{:<5}{}", self.effect.name(), if self.on { "on" } else { "off" }, self.reason)
    }
}

impl Effects {
    /// Infer the effects from the scene, then apply the scene's forced switches.
    ///
    /// Inference:
    /// - elasticity: on unless `body.rigid` (a rigid body has no p_f, whatever is forced);
    /// - heat conduction: on when the body has a thermal patch;
    /// - thermal expansion: on when heat conduction is on and the body is not rigid. It
    ///   needs a temperature field (heat conduction) and a body that can deform; it does
    ///   *not* need elasticity: with elasticity forced off the displacement field is the
    ///   quasi-static thermal deformation B_fT p_T alone;
    /// - thermal inertia coupling: on when thermal expansion is on (the p_T-dependent mass
    ///   and quadratic velocity terms exist only if the temperature moves material);
    /// - thermoelastic heating: off (usually negligible; not implemented yet);
    /// - structural damping: on when elasticity is on and `reduction.damping_ratio > 0`;
    /// - gravity: on when `loads.gravity` is given and non-zero.
    ///
    /// A forced switch wins unless its prerequisite is off (then the effect is off; the
    /// validator reports such a scene as contradictory).
    pub fn resolve(scene: &Scene) -> Effects {
        let d = decide(scene);
        let on = |e: Effect| d.iter().any(|s| s.effect == e && s.on);
        Effects {
            elasticity: on(Effect::Elasticity),
            heat_conduction: on(Effect::HeatConduction),
            thermal_expansion: on(Effect::ThermalExpansion),
            thermal_inertia_coupling: on(Effect::ThermalInertiaCoupling),
            thermoelastic_heating: on(Effect::ThermoelasticHeating),
            structural_damping: on(Effect::StructuralDamping),
            gravity: on(Effect::Gravity),
        }
    }

    /// The effects of `scene` with, for each, on/off, inferred/forced and why (for the
    /// `reduce` report).
    pub fn report(scene: &Scene) -> Vec<EffectStatus> {
        decide(scene).to_vec()
    }

    /// Whether `e` is on.
    pub fn is_on(&self, e: Effect) -> bool {
        match e {
            Effect::Elasticity => self.elasticity,
            Effect::HeatConduction => self.heat_conduction,
            Effect::ThermalExpansion => self.thermal_expansion,
            Effect::ThermalInertiaCoupling => self.thermal_inertia_coupling,
            Effect::ThermoelasticHeating => self.thermoelastic_heating,
            Effect::StructuralDamping => self.structural_damping,
            Effect::Gravity => self.gravity,
        }
    }
}

/// The prerequisite of an effect that is not met, if any, given the effects decided so far
/// (in [`Effect::ALL`] order, each depends only on earlier ones). Shared by [`decide`] and
/// the validator so the rules are written once.
pub(super) fn unmet_prerequisite(e: Effect, scene: &Scene, decided: &[EffectStatus]) -> Option<&'static str> {
    let on = |x: Effect| decided.iter().any(|s| s.effect == x && s.on);
    match e {
        Effect::Elasticity if scene.body.rigid => Some("the body is rigid (body.rigid = true)"),
        Effect::ThermalExpansion if !on(Effect::HeatConduction) => {
            Some("it needs heat conduction (a temperature field to expand)")
        }
        Effect::ThermalExpansion if scene.body.rigid => Some("the body is rigid (body.rigid = true)"),
        Effect::ThermalInertiaCoupling if !on(Effect::ThermalExpansion) => {
            Some("it needs thermal expansion (only thermal deformation moves mass)")
        }
        Effect::ThermoelasticHeating if !(on(Effect::HeatConduction) && on(Effect::Elasticity)) => {
            Some("it needs heat conduction and elasticity")
        }
        Effect::StructuralDamping if !on(Effect::Elasticity) => Some("it needs elasticity (modes to damp)"),
        _ => None,
    }
}

/// Decide every effect, in [`Effect::ALL`] order.
fn decide(scene: &Scene) -> [EffectStatus; 7] {
    let mut out: Vec<EffectStatus> = Vec::with_capacity(7);
    for e in Effect::ALL {
        let (inferred, why) = infer(e, scene);
        let status = match (e.switch(&scene.effects), unmet_prerequisite(e, scene, &out)) {
            (Some(true), Some(unmet)) => EffectStatus {
                effect: e,
                on: false,
                origin: EffectOrigin::Forced,
                reason: format!("forced on but off: {unmet}"),
            },
            (Some(f), _) => EffectStatus {
                effect: e,
                on: f,
                origin: EffectOrigin::Forced,
                reason: format!("forced {} in [effects]", if f { "on" } else { "off" }),
            },
            (None, Some(unmet)) => EffectStatus {
                effect: e,
                on: false,
                origin: EffectOrigin::Inferred,
                reason: format!("inferred: {unmet}"),
            },
            (None, None) => EffectStatus {
                effect: e,
                on: inferred,
                origin: EffectOrigin::Inferred,
                reason: format!("inferred: {why}"),
            },
        };
        out.push(status);
    }
    match out.try_into() {
        Ok(a) => a,
        Err(_) => unreachable!("one status per effect"),
    }
}

/// What the scene alone says about `e` (prerequisites aside), and why.
fn infer(e: Effect, scene: &Scene) -> (bool, String) {
    let patches = scene.body.patches.len();
    match e {
        Effect::Elasticity => (true, "the body is flexible".into()),
        Effect::HeatConduction => {
            if patches > 0 {
                (true, format!("{patches} thermal patch{}", if patches == 1 { "" } else { "es" }))
            } else {
                (false, "no thermal patches".into())
            }
        }
        Effect::ThermalExpansion => (true, "heat conduction on a flexible body".into()),
        Effect::ThermalInertiaCoupling => (true, "thermal expansion is on".into()),
        Effect::ThermoelasticHeating => (false, "off unless forced (usually negligible)".into()),
        Effect::StructuralDamping => {
            let z = scene.reduction.damping_ratio;
            if z > 0.0 {
                (true, format!("reduction.damping_ratio = {z}"))
            } else {
                (false, "reduction.damping_ratio = 0".into())
            }
        }
        Effect::Gravity => match scene.loads.gravity {
            Some(g) if g.iter().any(|&x| x != 0.0) => (true, format!("loads.gravity = {g:?}")),
            Some(_) => (false, "loads.gravity is zero".into()),
            None => (false, "no loads.gravity".into()),
        },
    }
}
