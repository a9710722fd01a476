//! DOP853 (Dormand–Prince 8(5,3)): order of convergence on problems with closed-form
//! solutions, its tolerance, agreement with Dormand–Prince 5(4) on the RMCT, slip detection on
//! its samples, and determinism.
mod common;

use common::{prototype, rpm};
use rmct_core::slip::detect_slip;
use rmct_core::{Scenario, TimeSeries};
use rmct_reduced::dop853::Dop853;
use rmct_reduced::dopri::{DormandPrince, StepState, Tolerances};
use rmct_reduced::ode::{Samples, SegmentIntegrator, SolverStats};
use rmct_reduced::{Integrator, ReducedModel, ReducedOptions};
use std::f64::consts::PI;

/// y' = y·cos t, y(0) = 1: y = exp(sin t) (non-autonomous, nonlinear solution).
fn growth(t: f64, y: &[f64; 1]) -> [f64; 1] {
    [y[0] * t.cos()]
}

/// Runs DOP853 on `f` over [0, t1] and returns (end error, largest sample error, stats): the
/// samples every 0.01 s come from the dense output.
fn dop853_errors<const N: usize>(
    f: &impl Fn(f64, &[f64; N]) -> [f64; N],
    exact: &impl Fn(f64) -> [f64; N],
    t1: f64,
    tol: &Tolerances<N>,
    h0: f64,
) -> (f64, f64, SolverStats) {
    let times: Vec<f64> = (1..=(t1 * 100.0).round() as usize)
        .map(|k| k as f64 * 0.01)
        .collect();
    let mut sample_err: f64 = 0.0;
    let mut out = |t, y: &[f64; N]| {
        let e = exact(t);
        for i in 0..N {
            sample_err = sample_err.max((y[i] - e[i]).abs());
        }
    };
    let mut samples = Samples::new(&times, &mut out);
    let mut dop = Dop853 {
        tol: *tol,
        step: StepState::new(h0),
    };
    let y1 = dop
        .integrate_segment(f, 0.0, t1, exact(0.0), &mut samples)
        .unwrap();
    assert!(samples.cursor.done());
    let stats = samples.stats;
    let e = exact(t1);
    let end_err = (0..N).map(|i| (y1[i] - e[i]).abs()).fold(0.0, f64::max);
    (end_err, sample_err, stats)
}

/// Fixed steps h (error control off: huge tolerances, h_max = h). The global error of the
/// 8th-order method falls by 2⁸ = 256 when h is halved, at the step ends and (7th-order dense
/// output, local error O(h⁸)) at the samples in between. Accepted: 2^7.3 … 2^8.7 (the largest
/// steps are not fully asymptotic: exp(sin t) gives 378 from h = 0.4 to 0.2).
#[test]
fn dop853_is_eighth_order_with_a_seventh_order_dense_output() {
    let osc = |_t: f64, y: &[f64; 2]| [y[1], -y[0]];
    let osc_exact = |t: f64| [t.cos(), -t.sin()];
    let fixed = |h: f64| Tolerances {
        rtol: 1e10,
        atol: 1e10,
        h_max: h,
        absolute_only: [false; 1],
    };
    // oscillator over 10 s, h = 0.5 and 0.25 (errors ~2e-9 and ~9e-12, far above rounding)
    let tol2 = |h: f64| Tolerances {
        rtol: 1e10,
        atol: 1e10,
        h_max: h,
        absolute_only: [false; 2],
    };
    let (e1, s1, st1) = dop853_errors(&osc, &osc_exact, 10.0, &tol2(0.5), 0.5);
    let (e2, s2, st2) = dop853_errors(&osc, &osc_exact, 10.0, &tol2(0.25), 0.25);
    assert_eq!((st1.steps, st2.steps, st1.rejected), (20, 40, 0));
    let (r_end, r_dense) = (e1 / e2, s1 / s2);
    eprintln!("oscillator: end {e1:e} -> {e2:e} (ratio {r_end:.1}), samples {s1:e} -> {s2:e} (ratio {r_dense:.1})");
    assert!((158.0..416.0).contains(&r_end), "end-point ratio {r_end}");
    assert!(
        (158.0..416.0).contains(&r_dense),
        "dense-output ratio {r_dense}"
    );
    // y' = y cos t over 6 s, h = 0.4 and 0.2
    let exact = |t: f64| [t.sin().exp()];
    let (e1, s1, _) = dop853_errors(&growth, &exact, 6.0, &fixed(0.4), 0.4);
    let (e2, s2, _) = dop853_errors(&growth, &exact, 6.0, &fixed(0.2), 0.2);
    let (r_end, r_dense) = (e1 / e2, s1 / s2);
    eprintln!("exp(sin t): end {e1:e} -> {e2:e} (ratio {r_end:.1}), samples {s1:e} -> {s2:e} (ratio {r_dense:.1})");
    assert!((158.0..416.0).contains(&r_end), "end-point ratio {r_end}");
    assert!(
        (158.0..416.0).contains(&r_dense),
        "dense-output ratio {r_dense}"
    );
}

/// With error control, DOP853 meets its tolerance (dense output included), its step count
/// grows about like tol^(−1/8) (×1.33 per decade; Dormand–Prince 5(4): tol^(−1/5), ×1.58), and
/// at 1e-10 it takes far fewer steps than Dormand–Prince 5(4).
#[test]
fn dop853_meets_tolerance_with_fewer_steps_than_dormand_prince() {
    let exact = |t: f64| [t.sin().exp()];
    let tol = |x: f64| Tolerances {
        rtol: x,
        atol: x,
        h_max: 1.0,
        absolute_only: [false; 1],
    };
    let mut steps = Vec::new();
    for x in [1e-6, 1e-8, 1e-10] {
        let (end, dense, st) = dop853_errors(&growth, &exact, 20.0, &tol(x), 1e-3);
        eprintln!("tol {x:e}: end {end:e}, samples {dense:e}, {st:?}");
        // global error over 20 s (three periods of the solution) within a small multiple of the
        // error scale atol + rtol·max|y| (max y = e)
        let scale = x + x * std::f64::consts::E;
        assert!(
            end < 20.0 * scale && dense < 20.0 * scale,
            "tol {x}: {end} {dense}"
        );
        steps.push(st.steps as f64);
    }
    let per_decade = (steps[2] / steps[0]).powf(0.25);
    assert!((1.15..1.5).contains(&per_decade), "{steps:?}");
    let times: Vec<f64> = (1..=2000).map(|k| k as f64 * 0.01).collect();
    let mut ignore = |_, _: &[f64; 1]| {};
    let mut samples = Samples::new(&times, &mut ignore);
    DormandPrince {
        tol: tol(1e-10),
        step: StepState::new(1e-3),
    }
    .integrate_segment(&growth, 0.0, 20.0, [1.0], &mut samples)
    .unwrap();
    let dp = samples.stats;
    assert!(dp.steps as f64 > 3.0 * steps[2], "{dp:?} vs {steps:?}");
}

fn run(options: ReducedOptions, sc: &Scenario) -> (TimeSeries, SolverStats) {
    let d = prototype();
    let r = ReducedModel::new(&d, options)
        .unwrap()
        .run(&d.fem_fit_law(), sc)
        .unwrap();
    (r.series, r.stats)
}

/// The `studies simulate` integrator (DOP853, rtol 1e-7, 4 ms) against Dormand–Prince 5(4) at
/// rtol = atol = 1e-11 (itself within 2e-8 r/min of DOP853 at 1e-13) on the bench run: 20 s
/// at α = 30°, every 1 ms sample within 2e-4 r/min on both speeds and 1e-6 rad of twist, in
/// about a quarter of the steps of the Dormand–Prince default.
#[test]
fn simulate_integrator_agrees_with_tight_dormand_prince_on_the_prototype() {
    let sc = Scenario::step(6.44, 30f64.to_radians(), 20.0);
    let (a, sa) = run(
        ReducedOptions::default().with_integrator(Integrator::DOP853_SIMULATE),
        &sc,
    );
    let (b, _) = run(
        ReducedOptions::default().with_integrator(Integrator::DormandPrince {
            rtol: 1e-11,
            atol: 1e-11,
            h_max_s: 2e-3,
        }),
        &sc,
    );
    let (_, sd) = run(ReducedOptions::default(), &sc);
    assert_eq!(a.samples.len(), b.samples.len());
    let (mut dm, mut dh, mut dt): (f64, f64, f64) = (0.0, 0.0, 0.0);
    for (x, y) in a.samples.iter().zip(&b.samples) {
        assert_eq!(x.t_s, y.t_s);
        dm = dm.max(rpm((x.omega_m_rad_per_s - y.omega_m_rad_per_s).abs()));
        dh = dh.max(rpm((x.omega_h_rad_per_s - y.omega_h_rad_per_s).abs()));
        dt = dt.max((x.twist_rad() - y.twist_rad()).abs());
    }
    eprintln!("DOP853 {sa:?} vs DP5 default {sd:?}: max |d omega_m| {dm:e}, |d omega_h| {dh:e} r/min, |d twist| {dt:e} rad");
    assert!(dm < 2e-4 && dh < 2e-4 && dt < 1e-6, "{dm} {dh} {dt}");
    assert!(4 * sa.steps < sd.steps + sd.steps / 4, "{sa:?} {sd:?}");
}

/// A constant load above the pull-out torque (0.23 N·m at α = 0) slips; DOP853's samples show
/// the same event as Dormand–Prince 5(4)'s, to one sample; half of it does not slip (the load
/// is applied at t = 0 on the propeller at rest: 90 % still slips in the start transient).
#[test]
fn slip_is_detected_on_dop853_samples() {
    let po = |_a: f64| PI / 8.0;
    let mut sc = Scenario::step(6.44, 0.0, 2.0);
    let opts = |i| ReducedOptions::default().with_integrator(i);
    sc.load_torque_nm = 1.1 * 0.23;
    let (a, _) = run(opts(Integrator::DOP853_SIMULATE), &sc);
    let (b, _) = run(ReducedOptions::default(), &sc);
    let ea = detect_slip(&a, 4, &po).expect("DOP853: a load 10 % above pull-out slips");
    let eb = detect_slip(&b, 4, &po).expect("DP5: a load 10 % above pull-out slips");
    eprintln!("DOP853: {}\nDP5:    {}", ea.line(), eb.line());
    assert!((ea.t_s - eb.t_s).abs() <= 1e-3 + 1e-12, "{ea:?} {eb:?}");
    assert!(
        (ea.pull_out_crossed_s - eb.pull_out_crossed_s).abs() < 1e-6,
        "{ea:?} {eb:?}"
    );
    sc.load_torque_nm = 0.5 * 0.23;
    let (a, _) = run(opts(Integrator::DOP853_SIMULATE), &sc);
    assert!(
        detect_slip(&a, 4, &po).is_none(),
        "{:?}",
        detect_slip(&a, 4, &po)
    );
}

/// Same inputs, bitwise the same samples.
#[test]
fn dop853_is_deterministic() {
    let sc = Scenario::step(6.44, 30f64.to_radians(), 2.0);
    let opts = ReducedOptions::default().with_integrator(Integrator::DOP853_SIMULATE);
    let (a, sa) = run(opts, &sc);
    let (b, sb) = run(opts, &sc);
    assert_eq!(sa, sb);
    assert_eq!(a, b);
    for (x, y) in a.samples.iter().zip(&b.samples) {
        assert_eq!(x.omega_h_rad_per_s.to_bits(), y.omega_h_rad_per_s.to_bits());
    }
}

/// `run_observed` hands over every sample once, in order, in blocks of the length asked (the
/// last one shorter), and returns the samples of `run` bitwise.
#[test]
fn observed_blocks_are_the_samples_of_run() {
    let d = prototype();
    let sc = Scenario::step(6.44, 30f64.to_radians(), 1.0);
    let model = ReducedModel::new(
        &d,
        ReducedOptions::default().with_integrator(Integrator::DOP853_SIMULATE),
    )
    .unwrap();
    let law = d.fem_fit_law();
    let plain = model.run(&law, &sc).unwrap();
    for block in [1, 7, 1000, 1001, 5000] {
        let mut seen = Vec::new();
        let mut lengths = Vec::new();
        let observed = model
            .run_observed(&law, &sc, block, &mut |b| {
                lengths.push(b.len());
                seen.extend_from_slice(b);
            })
            .unwrap();
        assert_eq!(observed, plain);
        assert_eq!(seen, plain.series.samples, "block {block}");
        let (last, full) = lengths.split_last().unwrap();
        assert!(
            full.iter().all(|&n| n == block) && *last <= block,
            "{lengths:?}"
        );
    }
}
