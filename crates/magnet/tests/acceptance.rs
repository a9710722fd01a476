//! The prototype (geometry/chocron2014.toml, estimated dimensions, nothing calibrated since
//! uncalibrated): its predictions against eq. 15, the curve, the TorqueMap.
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
fn uncalibrated_peak_stiffness_and_alpha_ratio_against_eq_15() {
    // a finding, not a target: with its estimated dimensions and no calibration the
    // prototype's network is within a third of eq. 15's peak 0.23 N·m (0.162), within half of
    // its small-signal stiffness 0.92 N·m/rad (0.525), and within 0.07 of its α ratio
    // sqrt(cos 30°) = 0.93 (0.929)
    let n = network();
    let (p, k, r) = (peak(&n, 0.0, 0.0), stiffness(&n), alpha_ratio(&n));
    eprintln!(
        "uncalibrated prototype: peak {p:.4} N.m, stiffness {k:.4} N.m/rad, alpha ratio {r:.4}"
    );
    assert!((p - 0.23).abs() < 0.33 * 0.23, "{p}");
    assert!((k - 0.92).abs() < 0.5 * 0.92, "{k}");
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
    // coupling curve of the right size (RMS below 60 % of the 0.23 N·m peak; uncalibrated, the
    // prototype's peak is 0.162 N·m)
    let n = network();
    eprintln!("stiffness at alignment: {:.4} N.m/rad", stiffness(&n));
    eprintln!(
        "alpha-30 / alpha-0 peak ratio (mean over theta_h): {:.4}",
        alpha_ratio(&n)
    );
    for deg in [0.0f64, 15.0, 30.0] {
        let r = rms_vs_fit(&n, deg.to_radians());
        eprintln!("RMS vs eq. 15 at alpha = {deg} deg: {r:.4} N.m");
        assert!(r < 0.6 * 0.23, "{r}");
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
            .max((t.propeller_nm - direct.torques.propeller_nm).abs())
            .max((t.fork_nm - direct.torques.fork_nm).abs());
        worst_t = worst_t.max(e);
        sum2 += e * e;
        let u_ref = -(direct.coenergy_j - n.evaluate(&AngleState::default()).unwrap().coenergy_j);
        worst_u = worst_u.max((map.energy_j(&s) - u_ref).abs());
    }
    let rms_t = (sum2 / 200.0).sqrt();
    eprintln!("TorqueMap torque error worst {worst_t:.5} N.m, RMS {rms_t:.5} N.m; energy worst {worst_u:.3e} J");
    // documented bound (module doc of torque_map), relative to the network's own peak (0.162 N·m
    // uncalibrated): worst 3 % (at the steep onset of limb bridging), RMS 1 %; energy to 2 % of
    // the peak × 1 rad (a network calibrated to 0.23 N·m met 3 % and 0.5 %)
    let pk = peak(&n, 0.0, 0.0);
    assert!(worst_t < 0.03 * pk, "{worst_t} vs peak {pk}");
    assert!(rms_t < 0.01 * pk, "{rms_t} vs peak {pk}");
    assert!(worst_u < 0.02 * pk, "{worst_u}");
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
            (fd - map.torques(&s).motor_nm).abs() < 0.06 * pk,
            "{fd} vs {:?}",
            map.torques(&s)
        );
    }
}

#[test]
fn prototype_dimensions_are_estimates_and_nothing_is_calibrated() {
    let d = Design::from_toml_str(PROTO).unwrap();
    let sources: Vec<(String, f64, String)> = d
        .sources()
        .into_iter()
        .filter(|(k, _, _)| k.starts_with("magnetics.") && !k.starts_with("magnetics.steel."))
        .collect();
    assert!(
        sources.iter().all(|(_, _, s)| !s.contains("CALIBRATED")),
        "{sources:?}"
    );
    assert_eq!(d.magnetics.as_ref().unwrap().flux_leakage_factor.value, 1.0);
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

/// The direct network and the TorqueMaps agree within their documented error
/// (docs/models.md, "Reluctance network", map error) over 1 000 random states (fixed seed): the
/// default map (72 × 8 × 10 nodes, |α| ≤ 45°) over any twist, θh and |α| ≤ 40°, and the one-α
/// slice of the static metrics (36 × 4 nodes at α = 30°) over any twist and θh at α = 30°.
#[test]
fn torque_maps_agree_with_the_network_over_1000_random_states() {
    let n = network();
    let pk = peak(&n, 0.0, 0.0);
    let full = TorqueMap::build(&n, &TorqueMapOptions::default()).unwrap();
    let alpha = 30f64.to_radians();
    let slice = TorqueMap::slice(&n, alpha, 36, 4).unwrap();
    let mut x = 0x853c_49e6_748f_ea9bu64;
    let mut next = || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x >> 11) as f64 / (1u64 << 53) as f64
    };
    let err = |map: &TorqueMap, s: &AngleState| {
        let d = n.evaluate(s).unwrap().torques;
        let t = map.torques(s);
        [
            (t.motor_nm - d.motor_nm).abs(),
            (t.propeller_nm - d.propeller_nm).abs(),
            (t.fork_nm - d.fork_nm).abs(),
        ]
    };
    let (mut worst, mut sum2) = ([[0.0f64; 3]; 2], [[0.0f64; 3]; 2]);
    for _ in 0..1000 {
        let (d, th, a) = (
            (next() - 0.5) * 4.0 * PI,
            (next() - 0.5) * 4.0 * PI,
            (next() - 0.5) * 80f64.to_radians(),
        );
        for (m, (map, s)) in [
            (&full, AngleState::from_twist(d, th, a)),
            (&slice, AngleState::from_twist(d, th, alpha)),
        ]
        .into_iter()
        .enumerate()
        {
            let e = err(map, &s);
            for c in 0..3 {
                worst[m][c] = worst[m][c].max(e[c] / pk);
                sum2[m][c] += (e[c] / pk).powi(2);
            }
        }
    }
    let rms = sum2.map(|r| r.map(|s| (s / 1000.0).sqrt()));
    eprintln!(
        "default map: worst (motor, propeller, fork) {:?}, RMS {:?} of the peak",
        worst[0], rms[0]
    );
    eprintln!(
        "static slice: worst {:?}, RMS {:?} of the peak",
        worst[1], rms[1]
    );
    // documented (docs/models.md): default map worst 6.5 %, RMS 0.43 % of the peak; the slice
    // (4 θh nodes: it only locates the pull-out peaks) worst 9.9 %, RMS 1.3 %
    for c in 0..3 {
        assert!(
            worst[0][c] < 0.07 && rms[0][c] < 0.005,
            "default map {c}: {worst:?} {rms:?}"
        );
        assert!(
            worst[1][c] < 0.10 && rms[1][c] < 0.014,
            "slice {c}: {worst:?} {rms:?}"
        );
    }
}
