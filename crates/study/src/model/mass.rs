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

#[cfg(test)]
mod tests {
    use super::*;

    fn proto() -> Design {
        Design::from_toml_str(include_str!("../../../../geometry/chocron2014.toml")).unwrap()
    }

    /// The prototype's four 8 × 15 × 20 mm NdFeB blocks: V = 4·8·15·20 mm³ = 9.6 cm³,
    /// m = 7500 kg/m³ · V = 72 g; the cost and the torque density follow from the mass.
    #[test]
    fn the_prototype_magnets_weigh_72_g() {
        let m = mass_metrics(&proto(), &MassKeys::default(), Some(0.23)).unwrap();
        let v = 4.0 * 8e-3 * 15e-3 * 20e-3;
        let get = |k| m[&k].unwrap();
        assert!((get(Metric::MagnetVolumeM3) - v).abs() < 1e-18);
        assert!((get(Metric::MagnetMassKg) - 0.072).abs() < 1e-12);
        assert!((get(Metric::MagnetCostUsd) - 0.072 * 80.0).abs() < 1e-9);
        assert!((get(Metric::TorqueDensityNmPerKg) - 0.23 / 0.072).abs() < 1e-9);
        // envelope: the magnets span the ring's depth (l_m = l_p = 15 mm), so their flat outer
        // faces' corners, at √((R_i + l_m)² + (t_m/2)²) = √(36.5² + 4²) mm, stand out of the
        // ring's cylinder R_o = 36.5 mm; the axial length is the pole height
        let corner = (36.5e-3f64.powi(2) + 4e-3f64.powi(2)).sqrt();
        assert!((get(Metric::CarrierOuterDiameterM) - 2.0 * corner).abs() < 1e-12);
        assert!((get(Metric::CarrierAxialLengthM) - 28e-3).abs() < 1e-12);
        // another density and price scale mass and cost only
        let keys = MassKeys {
            magnet_density_kg_per_m3: 3750.0,
            steel_density_kg_per_m3: 7700.0,
            magnet_cost_usd_per_kg: 0.0,
        };
        let h = mass_metrics(&proto(), &keys, None).unwrap();
        assert!((h[&Metric::MagnetMassKg].unwrap() - 0.036).abs() < 1e-12);
        assert_eq!(h[&Metric::MagnetCostUsd], Some(0.0));
        assert_eq!(h[&Metric::TorqueDensityNmPerKg], None);
        assert_eq!(h[&Metric::RotorInertiaKgM2], m[&Metric::RotorInertiaKgM2]);
    }

    #[test]
    fn a_design_without_magnetics_has_no_mass_metrics() {
        let mut d = proto();
        d.magnetics = None;
        assert!(mass_metrics(&d, &MassKeys::default(), Some(0.2))
            .unwrap()
            .is_empty());
    }
}
