//! Options of the reduced model: the integrator and the locked-motor switch.

use crate::error::Error;

/// Time integrator of the reduced model. Both are deterministic (no threads, no randomness,
/// fixed operation order): the same inputs give bitwise the same samples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Integrator {
    /// Classical fixed-step Runge–Kutta 4 with step `dt_s` \[s\]; the last step before a
    /// breakpoint (voltage step, α-profile corner) or the end is shortened to land on it.
    /// Samples between steps by cubic Hermite interpolation.
    Rk4 {
        /// Step \[s\] (1e-4 resolves the 33 Hz coupling mode with < 1e-6 relative error).
        dt_s: f64,
    },
    /// Adaptive Dormand–Prince 5(4) with error control and its 4th-order dense output.
    ///
    /// Error scale per state component: angles (θm, twist) are controlled with the absolute
    /// tolerance `atol` only (θm grows without bound; a relative tolerance would let the twist
    /// degrade); current and speeds with `atol + rtol·|y|`.
    DormandPrince {
        /// Relative tolerance (default 1e-8).
        rtol: f64,
        /// Absolute tolerance, in the state's units (rad, A, rad/s) (default 1e-8).
        atol: f64,
        /// Largest step \[s\] (default 2e-3).
        h_max_s: f64,
    },
    /// Adaptive Dormand–Prince 8(5,3) ("DOP853", [`crate::dop853`]) with error control and its
    /// 7th-order dense output; the same error scales as [`Integrator::DormandPrince`].
    Dop853 {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance, in the state's units (rad, A, rad/s).
        atol: f64,
        /// Largest step \[s\].
        h_max_s: f64,
    },
}

impl Integrator {
    /// DOP853 at rtol = atol = 1e-7 with steps ≤ 4 ms: the integrator of `studies simulate`.
    ///
    /// On the 20 s, α = 30° run of the prototype it takes 5 267 steps (79 000 right-hand-side
    /// evaluations) for a largest speed error of 1.2e-4 r/min over the 1 ms samples, against
    /// 21 485 steps (139 000 evaluations) and 1.7e-4 r/min for the Dormand–Prince default
    /// (`crates/reduced/README.md`). 4 ms is the explicit stability limit of DOP853 on the
    /// electrical mode of the prototype: |h·λ| ≤ 6.39 on the negative real axis with
    /// λ ≈ −R/L = −1/(0.654 ms); on a design with a faster electrical mode the error control
    /// keeps the steps stable, at the price of rejected steps.
    pub const DOP853_SIMULATE: Integrator = Integrator::Dop853 {
        rtol: 1e-7,
        atol: 1e-7,
        h_max_s: 4e-3,
    };
}

impl Default for Integrator {
    /// Dormand–Prince with rtol = 1e-8, atol = 1e-8, h_max = 2 ms.
    fn default() -> Self {
        Integrator::DormandPrince {
            rtol: 1e-8,
            atol: 1e-8,
            h_max_s: 2e-3,
        }
    }
}

/// Options of [`crate::ReducedModel`].
///
/// `ReducedOptions::default()`:
/// - `integrator`: [`Integrator::DormandPrince`] `{ rtol: 1e-8, atol: 1e-8, h_max_s: 2e-3 }`;
/// - `lock_motor`: `false`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ReducedOptions {
    /// Time integrator (default: Dormand–Prince 5(4)).
    pub integrator: Integrator,
    /// Lock the motor shaft: ω_m ≡ 0 and θm fixed at its initial value (the free oscillation of
    /// the propeller against a locked motor, eq. 19). Default `false`.
    pub lock_motor: bool,
}

impl ReducedOptions {
    /// Fixed-step RK4 with step `dt_s`, motor free.
    pub fn rk4(dt_s: f64) -> Self {
        Self {
            integrator: Integrator::Rk4 { dt_s },
            lock_motor: false,
        }
    }

    /// The same options with another integrator.
    pub fn with_integrator(self, integrator: Integrator) -> Self {
        Self { integrator, ..self }
    }

    /// The same options with the motor locked (or not).
    pub fn with_motor_locked(self, lock_motor: bool) -> Self {
        Self { lock_motor, ..self }
    }

    /// Checks the integrator parameters (finite and > 0).
    pub fn validate(&self) -> Result<(), Error> {
        let pos = |name: &'static str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(Error::InvalidOption {
                    name,
                    message: format!("must be a finite number > 0, got {v}"),
                })
            }
        };
        match self.integrator {
            Integrator::Rk4 { dt_s } => pos("rk4.dt_s", dt_s),
            Integrator::DormandPrince {
                rtol,
                atol,
                h_max_s,
            } => {
                pos("dormand_prince.rtol", rtol)?;
                pos("dormand_prince.atol", atol)?;
                pos("dormand_prince.h_max_s", h_max_s)
            }
            Integrator::Dop853 {
                rtol,
                atol,
                h_max_s,
            } => {
                pos("dop853.rtol", rtol)?;
                pos("dop853.atol", atol)?;
                pos("dop853.h_max_s", h_max_s)
            }
        }
    }
}
