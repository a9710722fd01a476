//! The mass, envelope and cost metrics of a design's bodies (`rmct_magnet::mass`) and the
//! study-file keys they take (`[metrics]`, docs/metrics.md).

use crate::model::metrics::Metric;
use rmct_core::Design;
use rmct_magnet::{mass_properties, Densities, Geometry};
use serde::Serialize;
use std::collections::BTreeMap;

/// Default magnet density [kg/m³]: sintered NdFeB, 7.4–7.6 g/cm³ in magnet makers'
/// datasheets (docs/metrics.md).
pub const NDFEB_DENSITY_KG_PER_M3: f64 = 7500.0;
/// Default steel density [kg/m³]: AISI 430 ferritic stainless steel, 7.70 g/cm³ (ASTM A240
/// datasheets; docs/metrics.md).
pub const AISI430_DENSITY_KG_PER_M3: f64 = 7700.0;
/// Default magnet price [USD/kg]: estimated, sintered NdFeB N35 blocks bought by the hundred
/// (docs/metrics.md).
pub const NDFEB_COST_USD_PER_KG: f64 = 80.0;

/// The material keys of the mass metrics.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MassKeys {
    /// `metrics.magnet_density_kg_per_m3`.
    pub magnet_density_kg_per_m3: f64,
    /// `metrics.steel_density_kg_per_m3`.
    pub steel_density_kg_per_m3: f64,
    /// `metrics.magnet_cost_usd_per_kg`.
    pub magnet_cost_usd_per_kg: f64,
}

impl Default for MassKeys {
    fn default() -> Self {
        Self {
            magnet_density_kg_per_m3: NDFEB_DENSITY_KG_PER_M3,
            steel_density_kg_per_m3: AISI430_DENSITY_KG_PER_M3,
            magnet_cost_usd_per_kg: NDFEB_COST_USD_PER_KG,
        }
    }
}

/// The mass metrics of `design` (`None` without a `[magnetics]` section); torque density
/// from `slip_torque_nm` when given.
pub fn mass_metrics(
    design: &Design,
    keys: &MassKeys,
    slip_torque_nm: Option<f64>,
) -> Result<BTreeMap<Metric, Option<f64>>, rmct_magnet::Error> {
    let mut out = BTreeMap::new();
    let Some(m) = &design.magnetics else {
        return Ok(out);
    };
    let g = Geometry::from_design(m)?;
    let p = mass_properties(
        &g,
        &Densities {
            magnet_kg_per_m3: keys.magnet_density_kg_per_m3,
            steel_kg_per_m3: keys.steel_density_kg_per_m3,
        },
    );
    out.insert(Metric::MagnetVolumeM3, Some(p.magnet_volume_m3));
    out.insert(Metric::MagnetMassKg, Some(p.magnet_mass_kg));
    out.insert(Metric::CarrierSteelMassKg, Some(p.carrier_steel_mass_kg));
    out.insert(Metric::RotorSteelMassKg, Some(p.rotor_steel_mass_kg));
    out.insert(Metric::RotorInertiaKgM2, Some(p.rotor_inertia_kg_m2));
    out.insert(
        Metric::CarrierOuterDiameterM,
        Some(p.carrier_outer_diameter_m),
    );
    out.insert(Metric::CarrierAxialLengthM, Some(p.carrier_axial_length_m));
    out.insert(
        Metric::TorqueDensityNmPerKg,
        slip_torque_nm
            .filter(|_| p.magnet_mass_kg > 0.0)
            .map(|t| t / p.magnet_mass_kg),
    );
    out.insert(
        Metric::MagnetCostUsd,
        Some(p.magnet_mass_kg * keys.magnet_cost_usd_per_kg),
    );
    Ok(out)
}
