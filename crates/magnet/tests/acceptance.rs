//! The prototype (geometry/chocron2014.toml, estimated dimensions, one calibrated scalar):
//! calibration check, the two predictions of issue 3, the curve against eq. 15, the TorqueMap.
use rmct_core::design::Design;
use rmct_core::{AngleState, CouplingLaw, FemFit};
use rmct_magnet::{ReluctanceNetwork, TorqueMap, TorqueMapOptions};
use std::f64::consts::PI;

const PROTO: &str = include_str!("../../../geometry/chocron2014.toml");

fn network() -> ReluctanceNetwork {
    ReluctanceNetwork::from_design(&Design::from_toml_str(PROTO).unwrap()).unwrap()
}

fn tm(n: &ReluctanceNetwork, d: f64, th: f64, a: f64) -> f64 {
    n.evaluate(&AngleState::from_twist(d, th, a))
        .unwrap()
        .torques
        .motor_nm
}

/// Peak of −T_m over twist ∈ [0, 45°] (0.25° steps).
fn peak(n: &ReluctanceNetwork, th: f64, a: f64) -> f64 {
    (0..=180)
        .map(|i| -tm(n, (i as f64 * 0.25).to_radians(), th, a))
        .fold(f64::MIN, f64::max)
}

/// Stiffness dT_h/dδ at δ = 0 (central difference, 1e-4 rad).
fn stiffness(n: &ReluctanceNetwork) -> f64 {
    let t = |d: f64| {
        n.evaluate(&AngleState::from_twist(d, 0.0, 0.0))
            .unwrap()
            .torques
            .propeller_nm
    };
    (t(1e-4) - t(-1e-4)) / 2e-4
}

/// Ratio of the motor-axis peak at α = 30° (mean over θh in one pitch) to the peak at α = 0.
fn alpha_ratio(n: &ReluctanceNetwork) -> f64 {
    let p0 = peak(n, 0.0, 0.0);
    let p30: f64 = (0..9)
        .map(|k| peak(n, (k as f64 * 10.0).to_radians(), 30f64.to_radians()))
        .sum::<f64>()
        / 9.0;
    p30 / p0
}

#[test]
fn calibrated_peak_is_the_fem_fits_0_23_nm() {
    // the one calibrated scalar (magnetics.flux_leakage_factor) reproduces eq. 15's peak
    let p = peak(&network(), 0.0, 0.0);
    assert!((p - 0.23).abs() < 0.005, "{p}");
}

#[test]
fn stiffness_at_alignment_within_20_percent_of_0_95() {
    let k = stiffness(&network());
    assert!((k - 0.95).abs() < 0.2 * 0.95, "{k}");
}

#[test]
fn alpha_30_peak_ratio_within_0_07_of_sqrt_cos_30() {
    let r = alpha_ratio(&network());
    assert!((r - 30f64.to_radians().cos().sqrt()).abs() < 0.07, "{r}");
}

/// RMS difference of the motor torque over one period of twist vs eq. 15 at θh = 0.
fn rms_vs_fit(n: &ReluctanceNetwork, a: f64) -> f64 {
    let fit = FemFit::default();
    let k = 360;
    let s2: f64 = (0..k)
        .map(|i| {
            let s = AngleState::from_twist(2.0 * PI * i as f64 / k as f64, 0.0, a);
            (n.evaluate(&s).unwrap().torques.motor_nm - fit.torques(&s).motor_nm).powi(2)
        })
        .sum();
    (s2 / k as f64).sqrt()
}

#[test]
fn report_predictions_and_curve_against_eq_15() {
    // printed for the note (cargo test -- --nocapture); the bound only says the curve is a
    // coupling curve of the right size (RMS below half of the 0.23 N·m peak)
    let n = network();
    eprintln!("stiffness at alignment: {:.4} N.m/rad", stiffness(&n));
    eprintln!(
        "alpha-30 / alpha-0 peak ratio (mean over theta_h): {:.4}",
        alpha_ratio(&n)
    );
    for deg in [0.0f64, 15.0, 30.0] {
        let r = rms_vs_fit(&n, deg.to_radians());
        eprintln!("RMS vs eq. 15 at alpha = {deg} deg: {r:.4} N.m");
        assert!(r < 0.115, "{r}");
    }
}

#[test]
fn torque_map_interpolates_the_network() {
    let n = network();
    let map = TorqueMap::build(&n, &TorqueMapOptions::default()).unwrap();
    assert_eq!(map.name(), "reluctance");
    assert_eq!(map.pole_count(), 4);
    // deterministic pseudo-random states, |α| ≤ 40°, any θh and twist
    let mut x = 0x2545_f491_4f6c_dd1du64;
    let mut next = || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x >> 11) as f64 / (1u64 << 53) as f64
    };
    let (mut worst_t, mut worst_u, mut sum2) = (0.0f64, 0.0f64, 0.0f64);
    for _ in 0..200 {
        let s = AngleState::from_twist(
            (next() - 0.5) * 4.0 * PI,
            (next() - 0.5) * 4.0 * PI,
            (next() - 0.5) * 80f64.to_radians(),
        );
        let direct = n.evaluate(&s).unwrap();
        let t = map.torques(&s);
        let e = (t.motor_nm - direct.torques.motor_nm)
            .abs()
            .max((t.propeller_nm - direct.torques.propeller_nm).abs());
        worst_t = worst_t.max(e);
        sum2 += e * e;
        let u_ref = -(direct.coenergy_j - n.evaluate(&AngleState::default()).unwrap().coenergy_j);
        worst_u = worst_u.max((map.energy_j(&s) - u_ref).abs());
    }
    let rms_t = (sum2 / 200.0).sqrt();
    eprintln!("TorqueMap torque error worst {worst_t:.5} N.m, RMS {rms_t:.5} N.m; energy worst {worst_u:.3e} J");
    // documented bound (module doc of torque_map): worst 3 % of the 0.23 N·m peak (at the steep
    // onset of limb bridging near 28° twist), RMS 0.5 %; energy to 2 % of the peak × 1 rad
    assert!(worst_t < 0.03 * 0.23, "{worst_t}");
    assert!(rms_t < 0.005 * 0.23, "{rms_t}");
    assert!(worst_u < 0.02 * 0.23, "{worst_u}");
    // the map is energy-consistent to its interpolation error: T_m ≈ −∂U/∂θm
    for &(d, th, a) in &[(0.1, 0.2, 0.3), (0.3, 1.0, 0.0), (-0.2, 0.4, 0.5)] {
        let s = AngleState::from_twist(d, th, a);
        let h = 1e-4;
        let up = map.energy_j(&AngleState {
            theta_m_rad: s.theta_m_rad + h,
            ..s
        });
        let um = map.energy_j(&AngleState {
            theta_m_rad: s.theta_m_rad - h,
            ..s
        });
        let fd = -(up - um) / (2.0 * h);
        assert!(
            (fd - map.torques(&s).motor_nm).abs() < 0.03 * 0.23,
            "{fd} vs {:?}",
            map.torques(&s)
        );
    }
}

#[test]
#[ignore = "calibration helper: prints the flux_leakage_factor for a 0.23 N.m peak"]
fn calibrate_flux_leakage_factor() {
    // torque ∝ k² with linear steel; with saturation the fixed point k ← k·sqrt(0.23/peak)
    // converges in a few steps
    let d = Design::from_toml_str(PROTO).unwrap();
    let mut geo = rmct_magnet::Geometry::from_design(d.magnetics.as_ref().unwrap()).unwrap();
    for _ in 0..10 {
        let p = peak(&ReluctanceNetwork::from_geometry(geo.clone()), 0.0, 0.0);
        eprintln!("k = {:.6}: peak {p:.6} N.m", geo.flux_leakage_factor);
        if (p - 0.23).abs() < 1e-6 {
            break;
        }
        geo.flux_leakage_factor *= (0.23 / p).sqrt();
    }
}

#[test]
fn prototype_dimensions_are_estimates_and_one_scalar_is_calibrated() {
    let d = Design::from_toml_str(PROTO).unwrap();
    let sources: Vec<(String, f64, String)> = d
        .sources()
        .into_iter()
        .filter(|(k, _, _)| k.starts_with("magnetics.") && !k.starts_with("magnetics.steel."))
        .collect();
    let calibrated: Vec<&String> = sources
        .iter()
        .filter(|(_, _, s)| s.contains("CALIBRATED"))
        .map(|(k, _, _)| k)
        .collect();
    assert_eq!(calibrated, vec!["magnetics.flux_leakage_factor"]);
    for key in [
        "sphere_radius_mm",
        "limb_span_deg",
        "air_gap_mm",
        "pole_height_mm",
        "magnet_thickness_mm",
    ] {
        let (_, _, s) = sources
            .iter()
            .find(|(k, _, _)| k == &format!("magnetics.{key}"))
            .unwrap();
        assert!(s.starts_with("estimated"), "{key}: {s}");
    }
}

#[test]
fn alpha_enters_through_geometry_nonhomokinetic_ripple() {
    // at α = 30° and zero twist the torque is not zero except at θh = 0 and 45° (the magnetic
    // angles of the limbs, eq. 3, differ from the twist): the network, which only sees the 3-D
    // geometry, gives a ripple of the same sign as the FEM fit (built on eq. 3), and none at α = 0
    let n = network();
    let fit = FemFit::default();
    let a = 30f64.to_radians();
    let t = |th: f64, a: f64| {
        n.evaluate(&AngleState::from_twist(0.0, th.to_radians(), a))
            .unwrap()
            .torques
            .motor_nm
    };
    for th in [0.0, 45.0, 90.0] {
        assert!(t(th, a).abs() < 1e-6, "theta_h {th}: {}", t(th, a));
    }
    for th in [10.0f64, 20.0, 30.0, 55.0, 70.0] {
        let f = fit
            .torques(&AngleState::from_twist(0.0, th.to_radians(), a))
            .motor_nm;
        let net = t(th, a);
        eprintln!("theta_h {th}: network {net:.5} N.m, fit {f:.5} N.m");
        assert!(
            net * f > 0.0 && net.abs() > 1e-3,
            "theta_h {th}: network {net} vs fit {f}"
        );
        assert!(t(th, 0.0).abs() < 1e-7);
    }
}
