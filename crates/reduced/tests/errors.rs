//! Bad inputs and failing integrations give typed errors carrying numbers, never panics; a
//! voltage step inside the run is a segment boundary, handled identically by both integrators.
mod common;

use common::prototype;
use rmct_core::scenario::VoltageProfile;
use rmct_core::{Scenario, Simulator};
use rmct_reduced::dop853::Dop853;
use rmct_reduced::dopri::{DormandPrince, StepState, Tolerances};
use rmct_reduced::ode::{Samples, SegmentIntegrator};
use rmct_reduced::{Error, Integrator, ReducedModel, ReducedOptions};

#[test]
fn invalid_options_and_scenarios_are_errors() {
    let d = prototype();
    for bad in [
        ReducedOptions::rk4(0.0),
        ReducedOptions::rk4(f64::NAN),
        ReducedOptions::default().with_integrator(Integrator::DormandPrince {
            rtol: -1.0,
            atol: 1e-8,
            h_max_s: 1e-3,
        }),
    ] {
        assert!(matches!(
            ReducedModel::new(&d, bad),
            Err(Error::InvalidOption { .. })
        ));
    }
    let mut bad_design = d.clone();
    bad_design.motor.inertia_kg_m2.value = -1.0;
    assert!(matches!(
        ReducedModel::new(&bad_design, ReducedOptions::default()),
        Err(Error::Input(_))
    ));
    let m = ReducedModel::new(&d, ReducedOptions::default()).unwrap();
    let law = d.fem_fit_law();
    for sc in [
        Scenario::step(6.44, 0.0, -1.0),
        Scenario::step(6.44, 95f64.to_radians(), 1.0),
        Scenario::step(f64::NAN, 0.0, 1.0),
    ] {
        assert!(matches!(m.simulate(&law, &sc), Err(Error::Input(_))));
    }
}

/// y' = y², y(0) = 1 blows up at t = 1: the adaptive integrator stops there with an error
/// naming the time instead of looping or returning garbage.
#[test]
fn blow_up_stops_with_an_error_at_the_singularity() {
    let tol = Tolerances {
        rtol: 1e-8,
        atol: 1e-8,
        h_max: 0.1,
        absolute_only: [false],
    };
    let times = [2.0];
    let r = DormandPrince {
        tol,
        step: StepState::new(1e-3),
    }
    .integrate_segment(
        &|_t, y: &[f64; 1]| [y[0] * y[0]],
        0.0,
        2.0,
        [1.0],
        &mut Samples::new(&times, &mut |_, _| {}),
    );
    match r {
        Err(Error::StepSizeTooSmall { t_s, .. }) | Err(Error::NonFinite { t_s }) => {
            assert!((t_s - 1.0).abs() < 1e-3, "{t_s}")
        }
        other => panic!("{other:?}"),
    }
}

/// A voltage step at 0.3705 s (off both the sample grid and the RK4 grid): the response before
/// the step is at rest, and both integrators agree after it to 1e-6 of the speed.
#[test]
fn voltage_step_inside_the_run() {
    let d = prototype();
    let law = d.fem_fit_law();
    let mut sc = Scenario::step(0.0, 0.0, 1.5);
    sc.voltage = VoltageProfile::Step {
        before_v: 0.0,
        after_v: 6.44,
        at_s: 0.3705,
    };
    let run = |o| {
        ReducedModel::new(&d, o)
            .unwrap()
            .simulate(&law, &sc)
            .unwrap()
    };
    let (a, b) = (
        run(ReducedOptions::default()),
        run(ReducedOptions::rk4(1e-4)),
    );
    assert!(a
        .window(0.0, 0.37)
        .all(|s| s.omega_m_rad_per_s == 0.0 && s.current_a == 0.0));
    assert!(a.samples[400].current_a > 0.1);
    let max_dw = a
        .samples
        .iter()
        .zip(&b.samples)
        .map(|(x, y)| (x.omega_m_rad_per_s - y.omega_m_rad_per_s).abs())
        .fold(0.0, f64::max);
    assert!(max_dw < 1e-4, "{max_dw}");
}

/// A fast oscillation (ω = 1e5 rad/s, a period of 63 µs) over 10 s at a tight tolerance needs
/// millions of steps: with a budget of 1 000 both adaptive integrators stop with the budget's
/// error at the time reached, instead of running on.
#[test]
fn the_step_budget_ends_an_integration_that_needs_too_many_steps() {
    let tol = Tolerances {
        rtol: 1e-10,
        atol: 1e-10,
        h_max: 0.1,
        absolute_only: [false, false],
    };
    let w = 1e5;
    let f = |_t: f64, y: &[f64; 2]| [w * y[1], -w * y[0]];
    let times = [10.0];
    let step = StepState::new(1e-6).with_budget(1000);
    for dop853 in [false, true] {
        let mut ignore = |_, _: &[f64; 2]| {};
        let mut samples = Samples::new(&times, &mut ignore);
        let r = if dop853 {
            Dop853 { tol, step }.integrate_segment(&f, 0.0, 10.0, [1.0, 0.0], &mut samples)
        } else {
            DormandPrince { tol, step }.integrate_segment(&f, 0.0, 10.0, [1.0, 0.0], &mut samples)
        };
        let stats = samples.stats;
        match r {
            Err(Error::StepBudget { t_s, steps }) => {
                assert_eq!(steps, 1000);
                assert!(t_s > 0.0 && t_s < 10.0, "{t_s}");
                assert_eq!(stats.steps + stats.rejected, 1000);
            }
            other => panic!("{other:?}"),
        }
    }
    // the default budget: 1e6 steps per simulated second, at least 1e6
    assert_eq!(rmct_reduced::step_budget(0.1), 1_000_000);
    assert_eq!(rmct_reduced::step_budget(3.0), 3_000_000);
}
