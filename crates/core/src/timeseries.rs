//! The time series every dynamic model writes, the measurements taken on it, and the traits
//! every dynamic model implements ([`Simulator`], [`DynamicModel`]).

use crate::coupling::CouplingLaw;
use crate::propeller_load::{PropellerLoad, SharedPropellerLoad};
use crate::scenario::Scenario;
use std::sync::Arc;

/// One output sample (SI). Bushing fields are `None` for models that do not compute them.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sample {
    /// Time [s].
    pub t_s: f64,
    /// Motor angle θm [rad].
    pub theta_m_rad: f64,
    /// Propeller angle θh [rad].
    pub theta_h_rad: f64,
    /// Motor speed ω_m [rad/s].
    pub omega_m_rad_per_s: f64,
    /// Propeller speed ω_h [rad/s].
    pub omega_h_rad_per_s: f64,
    /// Motor current I_m [A].
    pub current_a: f64,
    /// Reconfiguration angle α [rad].
    pub alpha_rad: f64,
    /// Coupling torque on the motor about z1 [N·m] (negative when driving the propeller).
    pub motor_coupling_torque_nm: f64,
    /// Coupling torque on the propeller about z3 [N·m].
    pub propeller_coupling_torque_nm: f64,
    /// Servo torque about y0 the servo must deliver to follow and hold α [N·m]: fork and
    /// propeller inertia, fork friction and the field's holding torque −T_α.
    pub servo_torque_nm: f64,
    /// Eq. 11 as printed, τf = α̈·I_y23 + α̇·ω_h·(I_x3 − I_z3) + Γ_Ff, on the same trajectory
    /// [N·m] (no magnetic term; its gyroscopic term acts about x2, not y0: docs/models.md).
    pub servo_torque_eq11_nm: f64,
    /// Radial load on the propeller bushing [N].
    pub bushing_radial_load_n: Option<f64>,
    /// Friction torque of the bushing's radial-load term [N·m].
    pub bushing_friction_nm: Option<f64>,
    /// Propeller thrust along z3 [N] (0 without a propeller load).
    pub thrust_n: f64,
    /// Thrust component along z0, T·cos α [N].
    pub thrust_axial_n: f64,
    /// Thrust component along x0, T·sin α: the vectored (lateral) thrust [N].
    pub thrust_lateral_n: f64,
    /// Hydrodynamic torque on the propeller about z3, opposing positive ω_h [N·m].
    pub hydro_torque_nm: f64,
}

impl Sample {
    /// Twist θm − θh [rad].
    pub fn twist_rad(&self) -> f64 {
        self.theta_m_rad - self.theta_h_rad
    }
}

/// A uniformly sampled simulation output.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TimeSeries {
    /// Samples at t = 0, Δ, 2Δ, … up to the duration.
    pub samples: Vec<Sample>,
}

impl TimeSeries {
    /// The last sample.
    pub fn last(&self) -> Option<&Sample> {
        self.samples.last()
    }

    /// Samples with t in [t0, t1].
    pub fn window(&self, t0_s: f64, t1_s: f64) -> impl Iterator<Item = &Sample> {
        self.samples
            .iter()
            .filter(move |s| s.t_s >= t0_s - 1e-12 && s.t_s <= t1_s + 1e-12)
    }

    /// Mean of `f` over t in [t0, t1] (NaN if the window is empty).
    pub fn mean(&self, t0_s: f64, t1_s: f64, f: impl Fn(&Sample) -> f64) -> f64 {
        let (n, sum) = self
            .window(t0_s, t1_s)
            .fold((0usize, 0.0), |(n, s), x| (n + 1, s + f(x)));
        if n == 0 {
            f64::NAN
        } else {
            sum / n as f64
        }
    }

    /// Peak-to-peak of `f` over t in [t0, t1] (NaN if empty).
    pub fn peak_to_peak(&self, t0_s: f64, t1_s: f64, f: impl Fn(&Sample) -> f64) -> f64 {
        let (lo, hi) =
            self.window(t0_s, t1_s)
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
                    let v = f(x);
                    (lo.min(v), hi.max(v))
                });
        if lo.is_finite() {
            hi - lo
        } else {
            f64::NAN
        }
    }

    /// First time `f` reaches `fraction` of `final_value`, linearly interpolated between samples.
    pub fn rise_time_s(
        &self,
        fraction: f64,
        final_value: f64,
        f: impl Fn(&Sample) -> f64,
    ) -> Option<f64> {
        let target = fraction * final_value;
        self.samples.windows(2).find_map(|w| {
            let (a, b) = (f(&w[0]), f(&w[1]));
            if (a - target) * (b - target) <= 0.0 && a != b {
                Some(w[0].t_s + (target - a) / (b - a) * (w[1].t_s - w[0].t_s))
            } else {
                None
            }
        })
    }
}

/// A dynamic model of the RMCT that runs a [`Scenario`] with any coupling law.
pub trait Simulator {
    /// The model's error type.
    type Error: std::error::Error + Send + Sync + 'static;

    /// Runs `scenario` and returns the uniformly sampled time series.
    fn simulate(
        &self,
        coupling: &dyn CouplingLaw,
        scenario: &Scenario,
    ) -> Result<TimeSeries, Self::Error>;
}

/// The parameters of a dynamic model, read from a design (once, without validation: the model
/// checks them).
pub trait ModelParams: Sized {
    /// The parameters of `design`.
    fn from_design(design: &crate::Design) -> Self;
}

impl ModelParams for crate::drive::DriveParams {
    fn from_design(design: &crate::Design) -> Self {
        Self::from_design(design)
    }
}

/// How a dynamic model is built, the same for the reduced and the rigid model: from plain
/// parameters and options, or from a design, optionally with a hydrodynamic propeller load.
/// The model crates implement it; neither depends on the other.
pub trait DynamicModel: Sized {
    /// The plain parameters the model runs on (no design file needed).
    type Params: ModelParams;
    /// The model's numerical options (integrator, step).
    type Options;
    /// The model's error; a design's validation error converts into it.
    type Error: From<crate::Error>;

    /// Builds the model from `params` and `options`, both checked.
    fn from_params(params: Self::Params, options: Self::Options) -> Result<Self, Self::Error>;

    /// Where the model keeps its propeller load (`None`: no hydrodynamic load).
    fn propeller_load_slot(&mut self) -> &mut Option<SharedPropellerLoad>;

    /// Builds the model of `design` (validated first) with `options`.
    fn from_design(design: &crate::Design, options: Self::Options) -> Result<Self, Self::Error> {
        design.validate()?;
        Self::from_params(Self::Params::from_design(design), options)
    }

    /// The same model with a hydrodynamic propeller load Q(ω_h), T(ω_h) (rmct-hydro): the
    /// model subtracts its torque from the propeller's balance and samples torque and thrust.
    fn with_propeller_load(mut self, load: Arc<dyn PropellerLoad>) -> Self {
        *self.propeller_load_slot() = Some(SharedPropellerLoad(load));
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rise_time_of_an_exponential() {
        let tau = 0.35;
        let ts = TimeSeries {
            samples: (0..3001)
                .map(|i| {
                    let t = i as f64 * 1e-3;
                    Sample {
                        t_s: t,
                        omega_m_rad_per_s: 1.0 - (-t / tau).exp(),
                        ..Default::default()
                    }
                })
                .collect(),
        };
        let fin = ts.last().unwrap().omega_m_rad_per_s;
        let t63 = ts
            .rise_time_s(1.0 - (-1.0f64).exp(), 1.0, |s| s.omega_m_rad_per_s)
            .unwrap();
        assert!((t63 - tau).abs() < 1e-6, "{t63}");
        assert!((fin - 1.0).abs() < 2e-4);
        assert!((ts.peak_to_peak(0.0, 3.0, |s| s.omega_m_rad_per_s) - fin).abs() < 1e-12);
    }
}
