//! Effect selection: which physical effects a scene calls for. An effect that is off adds
//! no coordinates and no terms.

use super::{PatchLoad, Scene};
use serde::{Deserialize, Serialize};

/// One physical effect of DESIGN section 3.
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

/// The resolved effects of a scene (inferred, then forced where the scene says so).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Effects {
    pub elasticity: bool,
    pub heat_conduction: bool,
    pub thermal_expansion: bool,
    pub thermal_inertia_coupling: bool,
    pub thermoelastic_heating: bool,
    pub structural_damping: bool,
    pub gravity: bool,
}

impl Effects {
    /// Infer the effects from the scene, then apply the scene's forced switches.
    ///
    /// Inference: elasticity unless the body is rigid; heat conduction when any thermal
    /// patch exists; thermal expansion and thermal inertia coupling when both of those are
    /// on; structural damping when elastic and the damping ratio is positive; gravity when
    /// the scene gives a gravity vector; thermoelastic heating never (usually negligible).
    pub fn resolve(scene: &Scene) -> Effects {
        let sw = &scene.effects;
        let elastic_inferred = !scene.body.rigid;
        let elasticity = sw.elasticity.unwrap_or(elastic_inferred) && !scene.body.rigid;
        let has_thermal_load = scene.body.patches.iter().any(|p| {
            matches!(p.load, PatchLoad::Temperature { .. } | PatchLoad::HeatFlux { .. } | PatchLoad::Convection { .. })
        });
        let heat_conduction = sw.heat_conduction.unwrap_or(has_thermal_load);
        let thermal_expansion = heat_conduction && sw.thermal_expansion.unwrap_or(elasticity || true);
        let thermal_inertia_coupling =
            thermal_expansion && sw.thermal_inertia_coupling.unwrap_or(true);
        let thermoelastic_heating =
            heat_conduction && elasticity && sw.thermoelastic_heating.unwrap_or(false);
        let structural_damping =
            elasticity && sw.structural_damping.unwrap_or(scene.reduction.damping_ratio > 0.0);
        let gravity = sw.gravity.unwrap_or(scene.loads.gravity.is_some());
        Effects {
            elasticity,
            heat_conduction,
            thermal_expansion,
            thermal_inertia_coupling,
            thermoelastic_heating,
            structural_damping,
            gravity,
        }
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
