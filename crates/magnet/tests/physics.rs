//! Physics of the reluctance network : symmetries, energy, Kirchhoff,
//! scaling laws, co-energy derivative, errors instead of NaN.
use rmct_core::design::{magnetics::SteelModel, Design, MagneticsDesign};
use rmct_core::AngleState;
use rmct_magnet::{Error, ReluctanceNetwork};
use std::f64::consts::PI;

const PROTO: &str = include_str!("../../../geometry/chocron2014.toml");

fn proto() -> MagneticsDesign {
    Design::from_toml_str(PROTO).unwrap().magnetics.unwrap()
}

fn linear(mut m: MagneticsDesign, mu_r: f64) -> MagneticsDesign {
    m.steel.model = SteelModel::Constant;
    m.steel.relative_permeability.value = mu_r;
    m
}

fn net(m: &MagneticsDesign) -> ReluctanceNetwork {
    ReluctanceNetwork::new(m).unwrap()
}

/// The network of `m` with remanence `br` [T], which may exceed what the design validation
/// accepts for a real magnet (1.6 T): set on the SI geometry, past the validation.
fn net_with_remanence(m: &MagneticsDesign, br: f64) -> ReluctanceNetwork {
    let mut g = rmct_magnet::Geometry::from_design(m).unwrap();
    g.remanence_t = br * m.remanence_factor();
    ReluctanceNetwork::from_geometry(g)
}

fn tm(n: &ReluctanceNetwork, d: f64, th: f64, a: f64) -> f64 {
    n.evaluate(&AngleState::from_twist(d, th, a))
        .unwrap()
        .torques
        .motor_nm
}

/// Peak of −T_m over twist in [0, pitch/2] at 0.5° steps.
fn peak(n: &ReluctanceNetwork, th: f64, a: f64) -> f64 {
    let half = PI / n.pole_count() as f64;
    let steps = (half.to_degrees() * 2.0).round() as usize;
    (0..=steps)
        .map(|i| -tm(n, half * i as f64 / steps as f64, th, a))
        .fold(f64::MIN, f64::max)
}

#[test]
fn periodic_in_twist_with_period_2pi_over_n() {
    for m in [proto(), {
        let mut m = proto();
        m.pole_count = 6;
        m.limb_span_deg.value = 35.0;
        m.magnet_thickness_mm.value = 6.0;
        m
    }] {
        let n = net(&m);
        let p = 2.0 * PI / m.pole_count as f64;
        for &(d, th, a) in &[(0.1, 0.0, 0.0), (0.25, 0.3, 0.35), (-0.4, 1.1, 0.2)] {
            let t0 = n
                .evaluate(&AngleState::from_twist(d, th, a))
                .unwrap()
                .torques;
            let t1 = n
                .evaluate(&AngleState::from_twist(d + p, th, a))
                .unwrap()
                .torques;
            assert!((t0.motor_nm - t1.motor_nm).abs() < 1e-6, "{t0:?} {t1:?}");
            assert!(
                (t0.propeller_nm - t1.propeller_nm).abs() < 1e-6,
                "{t0:?} {t1:?}"
            );
        }
    }
}

#[test]
fn odd_about_alignment_and_zero_at_aligned_and_unaligned() {
    let n = net(&proto());
    let p = PI / 2.0;
    assert!(tm(&n, 0.0, 0.0, 0.0).abs() < 1e-7);
    assert!(tm(&n, 0.5 * p, 0.0, 0.0).abs() < 1e-7);
    for deg in [2.0f64, 7.0, 15.0, 19.0, 31.0, 40.0] {
        let d = deg.to_radians();
        let (a, b) = (tm(&n, d, 0.4, 0.0), tm(&n, -d, 0.4, 0.0));
        assert!((a + b).abs() < 1e-7, "{deg}: {a} vs {b}");
    }
    // restoring near alignment: motor torque negative for positive twist, propeller positive
    let t = n
        .evaluate(&AngleState::from_twist(0.05, 0.0, 0.0))
        .unwrap()
        .torques;
    assert!(t.motor_nm < 0.0 && t.propeller_nm > 0.0, "{t:?}");
}

#[test]
fn integral_over_one_period_is_zero() {
    // ∮ T_m dθm = W′(θm + p) − W′(θm) = 0 at fixed θh (trapezoid rule, 240 intervals)
    let n = net(&proto());
    let p = PI / 2.0;
    for &(th, a) in &[(0.0, 0.0), (0.3, 25f64.to_radians())] {
        let k = 240;
        let vals: Vec<f64> = (0..k)
            .map(|i| tm(&n, p * i as f64 / k as f64, th, a))
            .collect();
        let integral: f64 = vals.iter().sum::<f64>() * p / k as f64;
        let scale = vals.iter().fold(0.0f64, |m, v| m.max(v.abs())) * p;
        assert!(integral.abs() < 2e-3 * scale, "{integral} vs {scale}");
    }
}

#[test]
fn flux_is_conserved_at_every_node() {
    let n = net(&proto());
    for &(d, th, a) in &[(0.0, 0.0, 0.0), (0.3, 0.2, 0.5), (0.7, -1.0, -0.3)] {
        let s = n.evaluate(&AngleState::from_twist(d, th, a)).unwrap();
        assert!(
            s.max_node_flux_residual_wb < 1e-9 * s.source_flux_wb,
            "{} vs {}",
            s.max_node_flux_residual_wb,
            s.source_flux_wb
        );
    }
}

#[test]
fn torque_scales_as_remanence_squared_with_linear_steel() {
    let m = linear(proto(), 800.0);
    let mut m2 = m.clone();
    m2.remanence_t.value *= 1.3;
    let (n1, n2) = (net(&m), net(&m2));
    for &(d, th, a) in &[(0.2, 0.0, 0.0), (0.35, 0.4, 0.45)] {
        let (t1, t2) = (tm(&n1, d, th, a), tm(&n2, d, th, a));
        assert!((t2 / t1 - 1.69).abs() < 1e-6, "{}", t2 / t1);
    }
}

#[test]
fn saturation_lowers_the_peak() {
    // Roschke steel never exceeds its largest μr: the same design with linear steel at that μr
    // has the higher peak, and the gap widens as the flux grows (stronger magnets: B_r is scaled
    // beyond real grades only to drive the steel into saturation).
    let m = proto();
    let mu_max = (0..400)
        .map(|i| rmct_magnet::Steel::aisi_430().relative_permeability(i as f64 * 0.005))
        .fold(0.0f64, f64::max);
    let mut ratios = Vec::new();
    let mut steel_b = Vec::new();
    // the same magnet source fluxes as without the prototype's former calibration
    // (k·B_r with k = 0.736: 0.88, 1.47, 2.2 T); at 3 T uncalibrated the damped fixed point of
    // the saturation iteration no longer converges (reported as NotConverged)
    for br in [0.88, 1.47, 2.2] {
        let s = m.clone();
        let n = net_with_remanence(&s, br);
        let sat = peak(&n, 0.0, 0.0);
        steel_b.push(
            n.evaluate(&AngleState::from_twist(0.3, 0.0, 0.0))
                .unwrap()
                .steel_max_b_t,
        );
        let lin = peak(&net_with_remanence(&linear(s, mu_max), br), 0.0, 0.0);
        ratios.push(sat / lin);
    }
    assert!(ratios.iter().all(|&r| r < 1.0), "{ratios:?}");
    assert!(
        ratios[0] > ratios[1] && ratios[1] > ratios[2],
        "{ratios:?} (steel B {steel_b:?})"
    );
    assert!(
        ratios[2] < 0.9,
        "deep saturation must cost torque: {ratios:?} {steel_b:?}"
    );
}

#[test]
fn torque_falls_monotonically_with_the_gap() {
    let mut prev = f64::INFINITY;
    // from 1 mm up (below about 0.7 mm the estimated magnets, whose internal permeance is
    // then well below the gap's, limit the flux and the lumped torque stops rising)
    for g in [1.0, 1.5, 2.5, 4.0, 6.0] {
        let mut m = proto();
        m.air_gap_mm.value = g;
        let p = peak(&net(&m), 0.0, 0.0);
        assert!(p < prev, "gap {g} mm: {p} !< {prev}");
        prev = p;
    }
}

#[test]
fn alpha_zero_results_do_not_depend_on_theta_h() {
    let n = net(&proto());
    for d in [0.05, 0.3, 0.6] {
        let t0 = n.evaluate(&AngleState::from_twist(d, 0.0, 0.0)).unwrap();
        for th in [0.2, 0.7, 1.3, -2.9] {
            let t = n.evaluate(&AngleState::from_twist(d, th, 0.0)).unwrap();
            assert!((t.torques.motor_nm - t0.torques.motor_nm).abs() < 1e-7);
            assert!((t.torques.propeller_nm - t0.torques.propeller_nm).abs() < 1e-7);
            assert!((t.coenergy_j - t0.coenergy_j).abs() < 1e-9 * t0.coenergy_j);
        }
    }
}

/// Central difference of the co-energy with respect to θm and θh.
fn fd_torques(n: &ReluctanceNetwork, s: &AngleState, h: f64) -> (f64, f64) {
    let w = |s: AngleState| n.evaluate(&s).unwrap().coenergy_j;
    let dm = (w(AngleState {
        theta_m_rad: s.theta_m_rad + h,
        ..*s
    }) - w(AngleState {
        theta_m_rad: s.theta_m_rad - h,
        ..*s
    })) / (2.0 * h);
    let dh = (w(AngleState {
        theta_h_rad: s.theta_h_rad + h,
        ..*s
    }) - w(AngleState {
        theta_h_rad: s.theta_h_rad - h,
        ..*s
    })) / (2.0 * h);
    (dm, dh)
}

#[test]
fn analytic_torque_matches_finite_difference_of_coenergy() {
    for m in [proto(), linear(proto(), 800.0)] {
        let n = net(&m);
        let mut checked = 0;
        for &a in &[0.0, 20f64.to_radians()] {
            for &deg in &[4.0f64, 11.0, 17.0, 22.0] {
                let s = AngleState::from_twist(deg.to_radians(), 0.3, a);
                let t = n.evaluate(&s).unwrap().torques;
                let (fm, fh) = fd_torques(&n, &s, 1e-5);
                for (an, fd) in [(t.motor_nm, fm), (t.propeller_nm, fh)] {
                    if an.abs() > 0.03 {
                        assert!(
                            (an - fd).abs() < 0.01 * an.abs(),
                            "{deg} {a}: {an} vs fd {fd}"
                        );
                        checked += 1;
                    }
                }
            }
        }
        assert!(checked >= 12, "{checked}");
    }
}

/// At the symmetric poses a map's grid hits (a limb edge parallel to a face side, two fringe
/// breakpoints coinciding, and the poses µrad away from them) the torques are still the
/// derivatives of the co-energy: 200 grid poses of the prototype (saturating and linear steel),
/// within 10⁻⁷ N·m of the central difference of W′ (5·10⁻⁶ before the fringe integral was written
/// without its 1/w slope).
#[test]
fn torque_is_the_coenergy_derivative_at_grid_poses() {
    for m in [proto(), linear(proto(), 800.0)] {
        let n = net(&m);
        let p = 2.0 * PI / m.pole_count as f64;
        let mut worst = 0.0f64;
        for i in 0..200usize {
            let s = AngleState::from_twist(
                p * (i % 36) as f64 / 36.0 - 0.5 * p,
                p * ((i / 36) % 4) as f64 / 4.0,
                [0.0, 30f64, -15.0, 10.0][i % 4].to_radians(),
            );
            let t = n.evaluate(&s).unwrap().torques;
            let (fm, fh) = fd_torques(&n, &s, 1e-5);
            worst = worst
                .max((t.motor_nm - fm).abs())
                .max((t.propeller_nm - fh).abs());
        }
        assert!(worst < 1e-7, "{worst:e}");
    }
}

/// Where a limb's side edge lies in the tilt plane (θh = half the limb span, here 25°, at
/// α = 30°) it is parallel to the pole faces' sides in the chart, and near that pose two fringe
/// breakpoints are nearly coincident. The propeller torque is smooth there: over twists 2 µrad
/// apart its second differences stay at rounding level (they jittered by ±3·10⁻⁷ N·m, ±10 % of
/// the stiffness, before), and it moves by no more than its slope allows when θh moves by
/// 10⁻⁷ rad (it jumped by up to 5·10⁻⁵ N·m).
#[test]
fn torque_is_smooth_where_a_limb_edge_is_parallel_to_a_face_side() {
    let d = Design::from_toml_str_with(
        include_str!("../../../geometry/chocron2014.toml"),
        &[
            rmct_core::design::parse_override("magnetics.air_gap_mm=2.2").unwrap(),
            rmct_core::design::parse_override("magnetics.limb_span_deg=50").unwrap(),
            rmct_core::design::parse_override("magnetics.magnet_thickness_mm=5").unwrap(),
        ],
    )
    .unwrap();
    let n = ReluctanceNetwork::from_design(&d).unwrap();
    let (th, a) = (25f64.to_radians(), 30f64.to_radians());
    let t = |twist: f64, dth: f64| {
        n.evaluate(&AngleState::from_twist(twist, th + dth, a))
            .unwrap()
            .torques
            .propeller_nm
    };
    let ts: Vec<f64> = (-10..=10).map(|k| t(k as f64 * 2e-6, 0.0)).collect();
    for w in ts.windows(3) {
        let second = w[0] - 2.0 * w[1] + w[2];
        assert!(second.abs() < 1e-10, "{second:e} in {ts:?}");
    }
    let slope = (ts[20] - ts[0]) / 4e-5;
    assert!(slope > 0.1 && slope < 0.2, "{slope}");
    let t0 = t(0.0, 0.0);
    for k in [-3.0, -1.0, 1.0, 3.0] {
        let dt = t(0.0, k * 1e-7) - t0;
        assert!(dt.abs() < 1e-8, "θh + {k}e-7: {dt:e}");
    }
}

/// The mirror image in the plane of the motor and servo axes maps (δ, θh, α) onto
/// (−δ, −θh, α): the propeller torque is odd under it, so the stiffness dT_h/dδ at twist 0 is
/// even in θh. Three designs of the 1 000-design sweep at α = 30°, θh every 5° over a pitch:
/// within 10⁻⁵ (up to 30 % apart while the fringe integral's narrow intervals jittered).
#[test]
fn stiffness_is_even_in_theta_h() {
    let mut worst = 0.0f64;
    for (g, l, t) in [(2.6, 50.0, 5.0), (2.2, 50.0, 5.0), (1.2, 44.0, 10.0)] {
        let d = Design::from_toml_str_with(
            include_str!("../../../geometry/chocron2014.toml"),
            &[
                rmct_core::design::parse_override(&format!("magnetics.air_gap_mm={g}")).unwrap(),
                rmct_core::design::parse_override(&format!("magnetics.limb_span_deg={l}")).unwrap(),
                rmct_core::design::parse_override(&format!("magnetics.magnet_thickness_mm={t}"))
                    .unwrap(),
            ],
        )
        .unwrap();
        let n = ReluctanceNetwork::from_design(&d).unwrap();
        let a = 30f64.to_radians();
        let k = |th: f64| {
            let h = 1e-5;
            let f = |dl: f64| {
                n.propeller_torque_nm(&AngleState::from_twist(dl, th, a))
                    .unwrap()
            };
            (f(h) - f(-h)) / (2.0 * h)
        };
        for j in 1..18 {
            let th = (5.0 * j as f64).to_radians();
            let (kp, km) = (k(th), k(-th));
            worst = worst.max((kp - km).abs() / kp.abs().max(1e-3));
        }
    }
    assert!(worst < 1e-5, "{worst:e}");
}

#[test]
fn non_convergence_and_bad_states_are_errors_not_nan() {
    let mut n = net(&proto());
    n.options.max_iterations = 2;
    match n.evaluate(&AngleState::from_twist(0.2, 0.0, 0.0)) {
        Err(Error::NotConverged { iters, residual }) => {
            assert_eq!(iters, 2);
            assert!(residual > 0.0 && residual.is_finite());
        }
        other => panic!("{other:?}"),
    }
    let n = net(&proto());
    assert!(matches!(
        n.evaluate(&AngleState::from_twist(f64::NAN, 0.0, 0.0)),
        Err(Error::NonFinite { .. })
    ));
}

#[test]
fn reports_magnet_and_steel_operating_points() {
    let n = net(&proto());
    let s = n.evaluate(&AngleState::from_twist(0.3, 0.0, 0.0)).unwrap();
    // a magnet's B lies between 0 (short of demagnetisation) and B_r (open circuit at most)
    assert!(
        s.magnet_min_b_t > 0.0 && s.magnet_min_b_t < 1.2,
        "{}",
        s.magnet_min_b_t
    );
    assert!(s.steel_max_b_t > 0.0 && s.steel_max_b_t.is_finite());
    // every magnet reports its segments (one per strip of its inner face, plus one)
    let mut m: Vec<usize> = s
        .branches
        .iter()
        .filter_map(|b| match b.kind {
            rmct_magnet::network::BranchKind::Magnet(k) => Some(k),
            _ => None,
        })
        .collect();
    m.dedup();
    assert_eq!(m, vec![0, 1, 2, 3]);
}

#[test]
fn invalid_geometry_names_the_key() {
    for (set, key) in [
        ("magnetics.limb_span_deg=95", "magnetics.limb_span_deg"),
        ("magnetics.air_gap_mm=0", "magnetics.air_gap_mm"),
        (
            "magnetics.magnet_thickness_mm=30",
            "magnetics.magnet_thickness_mm",
        ),
        ("magnetics.core_radius_mm=25", "magnetics.core_radius_mm"),
        ("magnetics.pole_count=5", "magnetics.pole_count"),
    ] {
        let o = rmct_core::design::parse_override(set).unwrap();
        let e = Design::from_toml_str_with(PROTO, &[o]).unwrap_err();
        assert!(e.to_string().contains(key), "{set}: {e}");
    }
    let mut d = Design::from_toml_str(PROTO).unwrap();
    d.magnetics = None;
    assert!(matches!(
        ReluctanceNetwork::from_design(&d),
        Err(Error::NoMagnetics)
    ));
}

#[test]
fn evaluation_is_deterministic() {
    let n = net(&proto());
    let s = AngleState::from_twist(0.3, 0.7, 0.4);
    let (a, b) = (n.evaluate(&s).unwrap(), n.evaluate(&s).unwrap());
    assert_eq!(a.torques.motor_nm.to_bits(), b.torques.motor_nm.to_bits());
    assert_eq!(a.coenergy_j.to_bits(), b.coenergy_j.to_bits());
}

#[test]
fn other_pole_counts_solve_everywhere_without_nan() {
    // N from 2 to 24 with magnets and limbs scaled to the pitch: every state solves, finite
    for n in [2u32, 6, 12, 24] {
        let mut m = proto();
        m.pole_count = n;
        let pitch_deg = 360.0 / n as f64;
        m.limb_span_deg.value = 0.6 * pitch_deg;
        let chord = 2.0 * 21.5 * (PI / n as f64).sin();
        m.magnet_thickness_mm.value = (0.35 * chord).min(8.0);
        let net = ReluctanceNetwork::new(&m).unwrap();
        for i in 0..40 {
            let x = i as f64;
            let s = AngleState::from_twist(0.37 * x, 1.13 * x, (0.07 * x).sin() * 0.7);
            let r = net.evaluate(&s).unwrap();
            assert!(r.torques.motor_nm.is_finite() && r.torques.propeller_nm.is_finite());
            assert!(r.max_node_flux_residual_wb < 1e-9 * r.source_flux_wb);
        }
        // restoring at small twist for every N
        let t = net
            .evaluate(&AngleState::from_twist(0.1 * PI / n as f64, 0.0, 0.0))
            .unwrap();
        assert!(t.torques.propeller_nm > 0.0, "N = {n}: {:?}", t.torques);
    }
}

/// Regression: an element was dropped at |d| > π/2 + h while its fringe permeance was not zero,
/// and the finite difference ∂G/∂θ across the cut gave a 163 N·m spike at 35° twist for N = 2
/// with 110° limbs. The torque must stay bounded by the magnets' energy: here by 2× the
/// N = 4 prototype's peak, everywhere over a period, with steps fine enough to catch a spike.
#[test]
fn wide_limbs_have_no_torque_spike_where_an_element_leaves_the_chart() {
    let mut m = proto();
    m.pole_count = 2;
    m.limb_span_deg.value = 110.0;
    let n = net(&m);
    for i in 0..=720 {
        let d = -PI / 2.0 + PI * i as f64 / 720.0;
        let t = tm(&n, d, 0.0, 0.0);
        assert!(t.abs() < 0.46, "twist {:.2} deg: {t} N.m", d.to_degrees());
    }
}

/// Central difference of the co-energy with respect to α at fixed θm, θh.
fn fd_fork(n: &ReluctanceNetwork, s: &AngleState, h: f64) -> f64 {
    let w = |a: f64| {
        n.evaluate(&AngleState { alpha_rad: a, ..*s })
            .unwrap()
            .coenergy_j
    };
    (w(s.alpha_rad + h) - w(s.alpha_rad - h)) / (2.0 * h)
}

#[test]
fn fork_torque_is_the_alpha_derivative_of_the_coenergy() {
    // T_α = ½·Σ u²·∂G/∂α (Tellegen, as for the twist torques) against ∂W′/∂α of the solved
    // network, linear and saturating steel, several poses
    for m in [proto(), linear(proto(), 800.0)] {
        let n = net(&m);
        let mut checked = 0;
        for &a in &[10f64, 20.0, 30.0] {
            for &(deg, th) in &[(0.0f64, 0.0), (7.0, 0.3), (15.0, 1.0), (28.0, 0.5)] {
                let s = AngleState::from_twist(deg.to_radians(), th, a.to_radians());
                let t = n.evaluate(&s).unwrap().torques.fork_nm;
                let fd = fd_fork(&n, &s, 1e-5);
                assert!(
                    (t - fd).abs() < 0.01 * t.abs().max(0.01),
                    "alpha {a} twist {deg} th {th}: {t} vs fd {fd}"
                );
                checked += 1;
            }
        }
        assert_eq!(checked, 12);
    }
}

#[test]
fn fork_torque_is_zero_at_alpha_zero_odd_in_alpha_and_restoring() {
    let n = net(&proto());
    for &(deg, th) in &[(0.0f64, 0.0), (9.0, 0.2), (20.0, 1.1), (40.0, 0.0)] {
        let d = deg.to_radians();
        let t0 = n.evaluate(&AngleState::from_twist(d, th, 0.0)).unwrap();
        assert!(t0.torques.fork_nm.abs() < 1e-12, "{:?}", t0.torques);
        // ∂W′/∂α at α = 0 by the co-energy itself: zero by the mirror symmetry z → −z
        let fd = fd_fork(&n, &AngleState::from_twist(d, th, 0.0), 1e-5);
        assert!(fd.abs() < 1e-6, "{fd}");
        for a in [10f64, 25.0] {
            let a = a.to_radians();
            let p = n.evaluate(&AngleState::from_twist(d, th, a)).unwrap();
            let m = n.evaluate(&AngleState::from_twist(d, th, -a)).unwrap();
            assert!(
                (p.torques.fork_nm + m.torques.fork_nm).abs() < 1e-6 * p.torques.fork_nm.abs(),
                "{:?} {:?}",
                p.torques,
                m.torques
            );
            // the field pulls a tilted rotor back toward α = 0
            assert!(p.torques.fork_nm < 0.0, "{:?}", p.torques);
        }
    }
}

#[test]
fn gap_contributions_obey_kirchhoff_at_the_limb_tips_and_sum_to_the_torque() {
    // at every limb tip, the flux the air-gap elements bring in leaves through the limb steel
    // and the limb-to-limb leakage; their torque shares (∂G/∂θh alone) sum to the propeller
    // torque of `evaluate`, which differentiates along θm, θh and α at once
    use rmct_magnet::network::BranchKind;
    let n = net(&linear(proto(), 1000.0));
    let k = n.pole_count();
    for (tw, a) in [(0.05, 0.0), (0.3, 0.0), (0.2, 0.5)] {
        let s = AngleState::from_twist(tw, 0.4, a);
        let parts = n.gap_contributions(&s).unwrap();
        let sol = n.evaluate(&s).unwrap();
        let mut balance = vec![0.0; k];
        for c in &parts {
            balance[c.limb] += c.flux_wb;
        }
        let mut scale = 0.0f64;
        for b in &sol.branches {
            match b.kind {
                BranchKind::Limb(j) => balance[j] -= b.flux_wb,
                BranchKind::LimbLeakage(j) => {
                    balance[j] -= b.flux_wb;
                    balance[(j + 1) % k] += b.flux_wb;
                }
                _ => {}
            }
            scale = scale.max(b.flux_wb.abs());
        }
        for (j, r) in balance.iter().enumerate() {
            assert!(
                r.abs() < 1e-9 * scale,
                "twist {tw}: limb {j} off by {r:e} Wb"
            );
        }
        let sum: f64 = parts.iter().map(|c| c.propeller_torque_nm).sum();
        let t = sol.torques.propeller_nm;
        assert!((sum - t).abs() <= 1e-9 * t.abs(), "{sum} vs {t}");
    }
}
