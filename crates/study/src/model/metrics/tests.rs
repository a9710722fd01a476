//! Metrics on laws with known answers. For the FEM-fit law at α = 0 every limb sees the twist
//! δ, so T_h = (A·N/2)·sin(Nδ): stiffness A·N²/2, pull-out A·N/2 at δ = π/(2N), no ripple.
use super::*;
use rmct_core::{FemFit, Projection};

fn fit(n: u32) -> FemFit {
    FemFit {
        pole_count: n,
        ..FemFit::default()
    }
}

#[test]
fn fem_fit_closed_forms_at_alpha_zero() {
    let s = static_metrics(&fit(4), 0.0, &StaticOptions::default());
    assert!((s.stiffness_nm_per_rad - 0.92).abs() < 1e-6, "{s:?}");
    assert!((s.slip_torque_nm - 0.23).abs() < 1e-12, "{s:?}");
    assert!((s.pullout_twist_deg - 22.5).abs() < 1e-5, "{s:?}");
    assert!(s.torque_ripple_pct.abs() < 1e-9, "{s:?}");
    for n in [2u32, 6, 8, 12] {
        let law = fit(n);
        let s = static_metrics(&law, 0.0, &StaticOptions::default());
        let nf = n as f64;
        assert!(
            (s.stiffness_nm_per_rad - 0.115 * nf * nf / 2.0).abs() < 1e-5 * nf * nf,
            "{n}: {s:?}"
        );
        assert!(
            (s.slip_torque_nm - 0.115 * nf / 2.0).abs() < 1e-12,
            "{n}: {s:?}"
        );
        assert!((s.pullout_twist_deg - 90.0 / nf).abs() < 1e-5, "{n}: {s:?}");
    }
}

#[test]
fn ripple_appears_at_thirty_degrees_from_nonhomokinetics() {
    let s = static_metrics(&fit(4), 30f64.to_radians(), &StaticOptions::default());
    assert!(s.torque_ripple_pct > 0.1, "{s:?}");
    // the paper projection scales by cos(α)^1.5 at worst: slip below the α = 0 value
    assert!(
        s.slip_torque_nm < 0.23 && s.slip_torque_nm > 0.23 * 0.5,
        "{s:?}"
    );
    // symmetric in α
    let m = static_metrics(&fit(4), -30f64.to_radians(), &StaticOptions::default());
    assert!((m.slip_torque_nm - s.slip_torque_nm).abs() < 1e-9);
}

#[test]
fn energy_projection_agrees_at_alpha_zero() {
    let law = FemFit {
        projection: Projection::Energy,
        ..FemFit::default()
    };
    let s = static_metrics(&law, 0.0, &StaticOptions::default());
    assert!((s.stiffness_nm_per_rad - 0.92).abs() < 1e-6 && (s.slip_torque_nm - 0.23).abs() < 1e-9);
}

#[test]
fn natural_frequency_of_the_prototype_is_32_9_hz() {
    let d =
        rmct_core::Design::from_toml_str(include_str!("../../../../../geometry/chocron2014.toml"))
            .unwrap();
    let s = static_metrics(&d.fem_fit_law(), 0.0, &StaticOptions::default());
    let f = natural_freq_hz(s.stiffness_nm_per_rad, d.propeller.inertia_z_kg_m2.value).unwrap();
    assert!((f - 32.9).abs() < 0.05, "{f}");
    assert_eq!(natural_freq_hz(0.92, -1.0), None);
}

#[test]
fn metric_names_are_the_documented_ones() {
    let names: Vec<&str> = Metric::ALL.iter().map(|m| m.name()).collect();
    assert_eq!(
        names,
        [
            "stiffness_nm_per_rad",
            "slip_torque_nm",
            "pullout_twist_deg",
            "torque_ripple_pct",
            "natural_freq_hz",
            "magnet_min_b_t",
            "steel_max_b_t",
            "speed_rpm",
            "speed_ripple_rpm",
            "speed_loss_rpm",
            "servo_torque_peak_nm",
            "slip_margin",
            "slips",
            "max_speed_before_slip_rpm",
            "thrust_n",
            "thrust_axial_n",
            "thrust_lateral_n",
            "hydro_torque_nm",
            "servo_holding_torque_nm",
            "servo_margin",
            "magnet_volume_m3",
            "magnet_mass_kg",
            "carrier_steel_mass_kg",
            "rotor_steel_mass_kg",
            "rotor_inertia_kg_m2",
            "carrier_outer_diameter_m",
            "carrier_axial_length_m",
            "torque_density_nm_per_kg",
            "magnet_cost_usd"
        ]
    );
    for m in Metric::ALL {
        let s = serde_json::to_string(&m).unwrap();
        assert_eq!(s, format!("\"{}\"", m.name()));
    }
}
