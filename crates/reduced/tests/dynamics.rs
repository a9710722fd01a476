//! Dynamics of the coupling: the natural frequency of eq. 19, synchronous running at α = 30°,
//! the speed lost at α = 30°, the nonhomokinetic ripple after the start-up ring-down.
mod common;

use common::{frictionless, prototype, rpm};
use rmct_core::scenario::InitialState;
use rmct_core::{CouplingLaw, FemFit, Projection, Scenario, Simulator, TimeSeries};
use rmct_reduced::{ReducedModel, ReducedOptions};

/// Frequency of a signal from its zero crossings (linear interpolation), over the whole series.
fn zero_crossing_frequency_hz(ts: &TimeSeries, f: impl Fn(&rmct_core::Sample) -> f64) -> f64 {
    let crossings: Vec<f64> = ts
        .samples
        .windows(2)
        .filter_map(|w| {
            let (a, b) = (f(&w[0]), f(&w[1]));
            (a * b < 0.0).then(|| w[0].t_s + a / (a - b) * (w[1].t_s - w[0].t_s))
        })
        .collect();
    assert!(crossings.len() > 10, "{} crossings", crossings.len());
    let n = crossings.len() - 1;
    n as f64 / (2.0 * (crossings[n] - crossings[0]))
}

/// Eq. 19: a small free oscillation of the propeller against a locked motor, without friction,
/// has f = √(K/I_z3)/2π = 32.9 Hz (paper; ±3 %), with K = 0.92 N·m/rad, the small-signal slope
/// of eq. 15 at alignment. The amplitude (0.5°) keeps the sin(4δ) nonlinearity below 1e-4.
#[test]
fn locked_motor_free_oscillation_is_at_32_9_hz() {
    let d = frictionless();
    let law = d.fem_fit_law();
    let mut sc = Scenario::step(0.0, 0.0, 1.0);
    sc.sample_interval_s = 1e-4;
    sc.initial = InitialState {
        twist_rad: 0.5f64.to_radians(),
        ..Default::default()
    };
    for options in [ReducedOptions::default(), ReducedOptions::rk4(1e-4)] {
        let m = ReducedModel::new(&d, options.with_motor_locked(true)).unwrap();
        let ts = m.simulate(&law, &sc).unwrap();
        assert!(ts.samples.iter().all(|s| s.omega_m_rad_per_s == 0.0));
        let f = zero_crossing_frequency_hz(&ts, |s| s.twist_rad());
        assert!((f / 32.9 - 1.0).abs() < 0.03, "{f} Hz");
        // and the mass-spring formula with the law's own stiffness, to 0.1 %
        let k = law.stiffness_nm_per_rad(&Default::default());
        let f_theory =
            (k / d.propeller.inertia_z_kg_m2.value).sqrt() / (2.0 * std::f64::consts::PI);
        assert!((f / f_theory - 1.0).abs() < 1e-3, "{f} vs {f_theory}");
        eprintln!(
            "free oscillation ({:?}): {f:.4} Hz (mass-spring {f_theory:.4} Hz)",
            options.integrator
        );
    }
}

fn steady_run(law: &FemFit, alpha_deg: f64, duration_s: f64) -> TimeSeries {
    let d = prototype();
    ReducedModel::new(&d, ReducedOptions::default())
        .unwrap()
        .simulate(
            law,
            &Scenario::step(6.44, alpha_deg.to_radians(), duration_s),
        )
        .unwrap()
}

/// At α = 30° the coupling still drives the propeller synchronously (mean speeds equal to
/// 0.1 %, twist bounded well below the pull-out twist π/8) with both projections.
#[test]
fn alpha_30_runs_stably_without_slip() {
    for projection in [Projection::Paper, Projection::Energy] {
        let law = FemFit {
            projection,
            ..prototype().fem_fit_law()
        };
        let ts = steady_run(&law, 30.0, 5.0);
        assert!(ts.samples.iter().all(|s| s.omega_m_rad_per_s.is_finite()));
        let wm = ts.mean(4.5, 5.0, |s| s.omega_m_rad_per_s);
        let wh = ts.mean(4.5, 5.0, |s| s.omega_h_rad_per_s);
        assert!((wh / wm - 1.0).abs() < 1e-3, "{projection:?}: {wm} {wh}");
        let max_twist = ts
            .samples
            .iter()
            .map(|s| s.twist_rad().abs())
            .fold(0.0, f64::max);
        assert!(max_twist < std::f64::consts::PI / 8.0, "{max_twist}");
    }
}

/// Speed lost at α = 30° against α = 0 (paper's measurement: about 100 r/min). With the paper's
/// projection (eq. 13) the motor must supply Γ_Fh/cos α to deliver Γ_Fh to the propeller, so in
/// steady state the loss is Δω = Γ_Fh·(1/cos α − 1)/(λ²/R + Γ_Fmf + Γ_Fhf) (times cos α on the
/// viscous part): we check the simulated loss against that to 10 %. The energy projection
/// transmits the mean torque without loss: its loss must be far below the paper's.
#[test]
fn speed_lost_at_alpha_30() {
    let d = prototype();
    let (m, p) = (&d.motor, &d.propeller);
    let mut losses = Vec::new();
    for projection in [Projection::Paper, Projection::Energy] {
        let law = FemFit {
            projection,
            ..d.fem_fit_law()
        };
        let w0 = steady_run(&law, 0.0, 6.0).mean(5.0, 6.0, |s| s.omega_m_rad_per_s);
        let w30 = steady_run(&law, 30.0, 6.0).mean(5.0, 6.0, |s| s.omega_m_rad_per_s);
        losses.push(rpm(w0 - w30));
        eprintln!(
            "{projection:?} projection: {:.2} r/min at alpha = 0, {:.2} at 30 deg, lost {:.2} r/min",
            rpm(w0),
            rpm(w30),
            rpm(w0 - w30)
        );
    }
    // steady state of eq. 14 with the paper projection, solved for ω at α = 30°
    let c = 30f64.to_radians().cos();
    let lam = m.torque_constant_nm_per_a.value;
    let drive = lam * 6.44 / m.resistance_ohm.value;
    let slope0 = lam * lam / m.resistance_ohm.value;
    let w_at = |c: f64| {
        (drive - m.dry_friction_nm.value - p.dry_friction_nm.value / c)
            / (slope0
                + m.viscous_friction_nm_s_per_rad.value
                + p.viscous_friction_nm_s_per_rad.value / c)
    };
    let predicted = rpm(w_at(1.0) - w_at(c));
    eprintln!("paper projection, steady-state prediction: {predicted:.2} r/min");
    assert!(
        (losses[0] / predicted - 1.0).abs() < 0.1,
        "{} vs {predicted}",
        losses[0]
    );
    assert!(losses[1].abs() < 0.1 * losses[0], "{losses:?}");
}

/// At α = 0 the coupling is homokinetic: once the start-up ring-down of the 33 Hz mode is over
/// the speed is constant. At α = 30° the nonhomokinetic ripple remains. Windows: [8, 10] s, after
/// a ring-down of ≈ 15 time constants 1/(ζ·ω_n) ≈ 0.5 s.
#[test]
fn ripple_after_ring_down() {
    let law = prototype().fem_fit_law();
    let ts0 = steady_run(&law, 0.0, 10.0);
    let ts30 = steady_run(&law, 30.0, 10.0);
    let ripple =
        |ts: &TimeSeries, f: fn(&rmct_core::Sample) -> f64| rpm(ts.peak_to_peak(8.0, 10.0, f));
    let (r0m, r0h) = (
        ripple(&ts0, |s| s.omega_m_rad_per_s),
        ripple(&ts0, |s| s.omega_h_rad_per_s),
    );
    let (r30m, r30h) = (
        ripple(&ts30, |s| s.omega_m_rad_per_s),
        ripple(&ts30, |s| s.omega_h_rad_per_s),
    );
    // the start-up ring-down, seen in the relative speed ω_m − ω_h, against its steady value
    let early = rpm(ts30.peak_to_peak(1.0, 3.0, |s| s.omega_m_rad_per_s - s.omega_h_rad_per_s));
    let late = rpm(ts30.peak_to_peak(8.0, 10.0, |s| s.omega_m_rad_per_s - s.omega_h_rad_per_s));
    eprintln!(
        "speed ripple p-p over [8, 10] s: alpha 0: motor {r0m:.4}, propeller {r0h:.4} r/min; \
         alpha 30: motor {r30m:.4}, propeller {r30h:.4} r/min; alpha 30 relative speed p-p over [1, 3] s {early:.3}, over [8, 10] s {late:.3} r/min"
    );
    assert!(r0h < 0.01 && r0m < 0.01, "{r0m} {r0h}");
    assert!(r30h > 10.0 * r0h.max(1e-3), "{r30h}");
    assert!(early > late, "ring-down: {early} then {late}");
}
