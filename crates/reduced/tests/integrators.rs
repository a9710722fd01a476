//! The integrators: convergence order on a problem with a known solution, agreement of RK4 and
//! Dormand–Prince on the RMCT, conservation of energy, determinism, the servo torque of eq. 11.
mod common;

use common::{frictionless, prototype};
use rmct_core::scenario::InitialState;
use rmct_core::{
    AlphaProfile, AngleState, CouplingLaw, FemFit, Projection, Scenario, Simulator, TimeSeries,
};
use rmct_reduced::dopri::{DormandPrince, StepState, Tolerances};
use rmct_reduced::ode::{Samples, SegmentIntegrator, SolverStats};
use rmct_reduced::rk4::Rk4;
use rmct_reduced::{Integrator, ReducedModel, ReducedOptions};

/// y'' = −y, y(0) = 1, y'(0) = 0: y = cos t. Max error over samples every 0.05 s up to 10 s.
fn oscillator_error(
    integrate: impl Fn(&[f64], &mut dyn FnMut(f64, &[f64; 2])) -> SolverStats,
) -> (f64, SolverStats) {
    let times: Vec<f64> = (1..=200).map(|k| k as f64 * 0.05).collect();
    let mut err: f64 = 0.0;
    let stats = integrate(&times, &mut |t, y| {
        err = err.max((y[0] - t.cos()).abs()).max((y[1] + t.sin()).abs());
    });
    (err, stats)
}

fn osc(_t: f64, y: &[f64; 2]) -> [f64; 2] {
    [y[1], -y[0]]
}

/// RK4 is fourth order (halving dt divides the error by 2⁴ = 16), including its Hermite samples
/// between steps (third order locally, fourth globally).
#[test]
fn rk4_is_fourth_order() {
    let run = |dt: f64| {
        oscillator_error(|times, out| {
            let mut samples = Samples::new(times, out);
            Rk4 { dt_s: dt }
                .integrate_segment(&osc, 0.0, 10.0, [1.0, 0.0], &mut samples)
                .unwrap();
            samples.stats
        })
        .0
    };
    let (e1, e2) = (run(0.02), run(0.01));
    let ratio = e1 / e2;
    assert!(ratio > 12.0 && ratio < 20.0, "{e1} {e2} {ratio}");
}

/// Dormand–Prince meets its tolerance, dense output included, and works harder for tighter
/// tolerances.
#[test]
fn dormand_prince_meets_tolerance() {
    let run = |tol: f64| {
        oscillator_error(|times, out| {
            let t = Tolerances {
                rtol: tol,
                atol: tol,
                h_max: 1.0,
                absolute_only: [false; 2],
            };
            let mut samples = Samples::new(times, out);
            DormandPrince {
                tol: t,
                step: StepState::new(1e-3),
            }
            .integrate_segment(&osc, 0.0, 10.0, [1.0, 0.0], &mut samples)
            .unwrap();
            samples.stats
        })
    };
    let (e6, s6) = run(1e-6);
    let (e9, s9) = run(1e-9);
    // global error over ~1.6 periods stays within a small multiple of the local tolerance
    assert!(e6 < 2e-5 && e9 < 2e-8, "{e6} {e9}");
    assert!(s9.steps > 3 * s6.steps, "{s6:?} {s9:?}");
}

fn run(d: &rmct_core::Design, law: &FemFit, options: ReducedOptions, sc: &Scenario) -> TimeSeries {
    ReducedModel::new(d, options)
        .unwrap()
        .simulate(law, sc)
        .unwrap()
}

/// The two integrators agree on the prototype at α = 30° (paper projection, nonhomokinetic
/// ripple present) sample by sample, to 1e-6 of the speed (1e-4 rad/s) and 1e-6 rad of twist.
/// (Against a reference at rtol 1e-12, RK4 at 1e-4 s is within 4e-7 rad/s, the default
/// Dormand–Prince within 3e-5 rad/s; the bound leaves margin for both.)
#[test]
fn rk4_and_dormand_prince_agree() {
    let d = prototype();
    let law = d.fem_fit_law();
    let sc = Scenario::step(6.44, 30f64.to_radians(), 2.0);
    let a = run(&d, &law, ReducedOptions::default(), &sc);
    let b = run(&d, &law, ReducedOptions::rk4(1e-4), &sc);
    assert_eq!(a.samples.len(), b.samples.len());
    let mut max_dw: f64 = 0.0;
    let mut max_dtwist: f64 = 0.0;
    for (x, y) in a.samples.iter().zip(&b.samples) {
        assert_eq!(x.t_s, y.t_s);
        max_dw = max_dw.max((x.omega_h_rad_per_s - y.omega_h_rad_per_s).abs());
        max_dtwist = max_dtwist.max((x.twist_rad() - y.twist_rad()).abs());
    }
    eprintln!("RK4 vs DP: max |d omega_h| {max_dw:e} rad/s, max |d twist| {max_dtwist:e} rad");
    assert!(max_dw < 1e-4 && max_dtwist < 1e-6, "{max_dw} {max_dtwist}");
}

/// Without friction and at U = 0, eq. 14 is conservative up to the Joule loss when the torques
/// derive from one energy: ½I_z1ω_m² + ½I_z3ω_h² + U_mag + ½LI² + ∫R·I²dt is constant (α = 0
/// with either projection; α = 30° with the energy projection). R = 1e-4 Ω (a real, small
/// resistance: the Joule loss is counted, not assumed away), the Joule integral by the trapezoid
/// rule on 0.1 ms samples. The paper's projection at α = 30° is not conservative (docs/references.md §1: its energy swings by ~10 %): the same check must fail there.
#[test]
fn energy_is_conserved_with_energy_consistent_torques() {
    let mut d = frictionless();
    d.motor.resistance_ohm.value = 1e-4;
    let mut sc = Scenario::step(0.0, 0.0, 2.0);
    sc.sample_interval_s = 1e-4;
    sc.initial = InitialState {
        theta_h_rad: 0.3,
        twist_rad: 0.15,
        omega_m_rad_per_s: 60.0,
        omega_h_rad_per_s: 40.0,
        current_a: 0.2,
    };
    let options = ReducedOptions::default().with_integrator(Integrator::DormandPrince {
        rtol: 1e-11,
        atol: 1e-11,
        h_max_s: 1e-3,
    });
    let drift = |projection: Projection, alpha_deg: f64| {
        let law = FemFit {
            projection,
            ..d.fem_fit_law()
        };
        let mut sc = sc.clone();
        sc.alpha = AlphaProfile::Constant {
            alpha_rad: alpha_deg.to_radians(),
        };
        let ts = run(&d, &law, options, &sc);
        let energy = |s: &rmct_core::Sample| {
            0.5 * d.motor.inertia_kg_m2.value * s.omega_m_rad_per_s.powi(2)
                + 0.5 * d.propeller.inertia_z_kg_m2.value * s.omega_h_rad_per_s.powi(2)
                + 0.5 * d.motor.inductance_h.value * s.current_a.powi(2)
                + law.energy_j(&rmct_core::AngleState {
                    theta_m_rad: s.theta_m_rad,
                    theta_h_rad: s.theta_h_rad,
                    alpha_rad: s.alpha_rad,
                })
        };
        let e0 = energy(&ts.samples[0]);
        let r = d.motor.resistance_ohm.value;
        let mut joule_j = 0.0;
        let mut swing = 0.0f64;
        for w in ts.samples.windows(2) {
            joule_j +=
                0.5 * r * (w[0].current_a.powi(2) + w[1].current_a.powi(2)) * (w[1].t_s - w[0].t_s);
            swing = swing.max((energy(&w[1]) + joule_j - e0).abs());
        }
        swing / e0.abs()
    };
    let conservative = [
        drift(Projection::Paper, 0.0),
        drift(Projection::Energy, 0.0),
        drift(Projection::Energy, 30.0),
    ];
    let paper30 = drift(Projection::Paper, 30.0);
    eprintln!("relative energy swing: conservative cases {conservative:?}, paper projection at 30 deg {paper30:e}");
    assert!(conservative.iter().all(|&x| x < 1e-7), "{conservative:?}");
    assert!(paper30 > 1e-3, "{paper30}");
}

/// Determinism: the same inputs give bitwise the same samples (both integrators, α moving).
#[test]
fn two_runs_are_bitwise_equal() {
    let d = prototype();
    let law = d.fem_fit_law();
    let mut sc = Scenario::step(6.44, 0.0, 1.0);
    sc.alpha = AlphaProfile::Move {
        from_rad: 0.0,
        to_rad: 30f64.to_radians(),
        start_s: 0.4,
        max_rate_rad_per_s: d.servo.max_speed_deg_per_s.value.to_radians(),
        max_accel_rad_per_s2: d.servo.max_accel_deg_per_s2.value.to_radians(),
    };
    for options in [ReducedOptions::default(), ReducedOptions::rk4(1e-4)] {
        let bits = |ts: &TimeSeries| -> Vec<u64> {
            ts.samples
                .iter()
                .flat_map(|s| {
                    [
                        s.t_s,
                        s.theta_m_rad,
                        s.theta_h_rad,
                        s.omega_m_rad_per_s,
                        s.omega_h_rad_per_s,
                        s.current_a,
                        s.alpha_rad,
                        s.motor_coupling_torque_nm,
                        s.propeller_coupling_torque_nm,
                        s.servo_torque_nm,
                    ]
                })
                .map(f64::to_bits)
                .collect()
        };
        assert_eq!(
            bits(&run(&d, &law, options, &sc)),
            bits(&run(&d, &law, options, &sc))
        );
    }
}

/// Servo torques on a move, with α̇ and α̈ taken by central differences of the sampled α
/// (independent of the profile's own derivatives), away from the profile's corners where α̈
/// jumps:
/// - the `servo_torque_eq11_nm` column is eq. 11 as printed, τf = α̈·I_y23 + α̇·ω_h·(I_x3 − I_z3)
///   + Γ_Ff(α̇);
/// - `servo_torque_nm` is Newton about y0 with the field's holding torque,
///   τ_s = α̈·I_y23 + Γ_Ff(α̇) − T_α, T_α the law's fork torque at the sample's angles.
#[test]
fn servo_torques_on_a_move_are_newton_with_holding_torque_and_eq11() {
    let d = prototype();
    let law = d.fem_fit_law();
    let mut sc = Scenario::step(6.44, 0.0, 1.0);
    sc.sample_interval_s = 1e-4;
    let (v, a) = (5.0, 100.0); // 50 ms accelerations and a 0.25 s cruise
    sc.alpha = AlphaProfile::Move {
        from_rad: 0.0,
        to_rad: 1.5,
        start_s: 0.5,
        max_rate_rad_per_s: v,
        max_accel_rad_per_s2: a,
    };
    let ts = run(&d, &law, ReducedOptions::default(), &sc);
    let corners = [0.5, 0.55, 0.8, 0.85];
    let h = sc.sample_interval_s;
    let mut checked = 0;
    for w in ts.samples.windows(3) {
        let t = w[1].t_s;
        if corners.iter().any(|c| (t - c).abs() < 3.0 * h) {
            continue;
        }
        let rate = (w[2].alpha_rad - w[0].alpha_rad) / (2.0 * h);
        let accel = (w[2].alpha_rad - 2.0 * w[1].alpha_rad + w[0].alpha_rad) / (h * h);
        let fork = d.fork.dry_friction_nm.value
            * (rate / d.friction.velocity_scale_rad_per_s.value).tanh()
            + d.fork.viscous_friction_nm_s_per_rad.value * rate;
        let eq11 = accel * d.fork.inertia_y_kg_m2.value
            + rate
                * w[1].omega_h_rad_per_s
                * (d.propeller.inertia_x_kg_m2.value - d.propeller.inertia_z_kg_m2.value)
            + fork;
        assert!(
            (w[1].servo_torque_eq11_nm - eq11).abs() < 1e-6,
            "t = {t}: {} vs {eq11}",
            w[1].servo_torque_eq11_nm
        );
        let t_alpha = law
            .torques(&AngleState {
                theta_m_rad: w[1].theta_m_rad,
                theta_h_rad: w[1].theta_h_rad,
                alpha_rad: w[1].alpha_rad,
            })
            .fork_nm;
        let newton = accel * d.fork.inertia_y_kg_m2.value + fork - t_alpha;
        assert!(
            (w[1].servo_torque_nm - newton).abs() < 1e-6,
            "t = {t}: {} vs {newton}",
            w[1].servo_torque_nm
        );
        checked += 1;
    }
    assert!(checked > 9000);
    // the move happened: the servo works during the acceleration, not before the move
    let at = |t: f64| ts.samples[(t / h).round() as usize].servo_torque_nm;
    assert!(
        at(0.52) > 0.5 * a * d.fork.inertia_y_kg_m2.value,
        "{}",
        at(0.52)
    );
    assert_eq!(at(0.3), 0.0);
    // after the move the servo holds α = 1.5 rad against the field's pull toward α = 0
    let hold = ts.mean(0.9, 1.0, |s| s.servo_torque_nm);
    assert!(hold > 0.0, "{hold}");
}
