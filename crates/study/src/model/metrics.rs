//! The metrics (names exactly as they appear in results; definitions in `docs/metrics.md`) and
//! the static ones, computed from any [`CouplingLaw`].
//!
//! With θh_j = 2π·j/M (j < M, M = `theta_h_steps`, one propeller revolution) and
//! T_h(δ, θh, α) the propeller torque at twist δ:
//! - `stiffness_nm_per_rad` = mean_j ∂T_h/∂δ (0, θh_j, α) (central difference, step 1e-5 rad);
//! - pull-out torque at θh_j: P_j = max_δ T_h(δ, θh_j, α) over one twist period (scan of
//!   `twist_steps` samples, then golden-section refinement to 1e-10 rad);
//! - `slip_torque_nm` = min_j P_j, `pullout_twist_deg` = the maximising δ at that j, wrapped to
//!   half a period around 0;
//! - `torque_ripple_pct` = 100·(max_j P_j − min_j P_j)/mean_j P_j;
//! - `natural_freq_hz` = √(K/I_z3)/2π with K = `stiffness_nm_per_rad` (eq. 19).

use rmct_core::{AngleState, CouplingLaw};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// The metric table: every metric's column name, unit, better direction and group, in column
/// order. It defines [`Metric`] (one variant a row, named by its column name in files) and
/// [`METRICS`]. Adding a metric is one row here and its value in its group's code
/// (`crate::evaluate::groups`).
macro_rules! metric_table {
    ($($(#[doc = $doc:literal])* $variant:ident = $name:literal, $unit:literal, $better:ident, $group:ident;)*) => {
        /// One result metric (its row of [`METRICS`]).
        #[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
        pub enum Metric {
            $($(#[doc = $doc])* #[serde(rename = $name)] $variant,)*
        }

        /// The metric table, in column order (see `metric_table!`).
        pub const METRICS: &[MetricInfo] = &[
            $(MetricInfo { metric: Metric::$variant, name: $name, unit: $unit, better: Better::$better, group: Group::$group },)*
        ];
    };
}

metric_table! {
    /// Slope of propeller torque vs twist at twist 0, averaged over θh [N·m/rad].
    StiffnessNmPerRad = "stiffness_nm_per_rad", "N·m/rad", Larger, Statics;
    /// Pull-out torque at the worst propeller angle [N·m].
    SlipTorqueNm = "slip_torque_nm", "N·m", Larger, Statics;
    /// Twist where the pull-out torque is reached [deg].
    PulloutTwistDeg = "pullout_twist_deg", "deg", Neither, Statics;
    /// Peak-to-peak of the pull-out torque over a revolution, % of its mean [%].
    TorqueRipplePct = "torque_ripple_pct", "%", Smaller, Statics;
    /// Coupling natural frequency √(K/I_z3)/2π [Hz].
    NaturalFreqHz = "natural_freq_hz", "Hz", Larger, Statics;
    /// Lowest flux density in a magnet (reluctance only) [T].
    MagnetMinBT = "magnet_min_b_t", "T", Larger, Health;
    /// Highest flux density in the steel (reluctance only) [T].
    SteelMaxBT = "steel_max_b_t", "T", Smaller, Health;
    /// Mean propeller speed over the end window of a voltage step [r/min].
    SpeedRpm = "speed_rpm", "r/min", Larger, Dynamic;
    /// Peak-to-peak propeller speed over the end window [r/min].
    SpeedRippleRpm = "speed_ripple_rpm", "r/min", Smaller, Dynamic;
    /// Speed at α = 0 minus speed at the row's α (same design, voltage, load) [r/min].
    SpeedLossRpm = "speed_loss_rpm", "r/min", Smaller, Dynamic;
    /// Largest |servo torque| over an α move 0 → α and the hold, holding included [N·m].
    ServoTorquePeakNm = "servo_torque_peak_nm", "N·m", Smaller, Servo;
    /// Pull-out torque over the steady propeller-axis load (hydro + friction + load) [-].
    SlipMargin = "slip_margin", "-", Larger, Hydro;
    /// 1 if the coupling loses synchronism in the scenario, else 0 [-].
    Slips = "slips", "-", Smaller, Hydro;
    /// Steady speed at which the propeller-axis load reaches the pull-out torque [r/min].
    MaxSpeedBeforeSlipRpm = "max_speed_before_slip_rpm", "r/min", Larger, Hydro;
    /// Steady propeller thrust along z3 [N].
    ThrustN = "thrust_n", "N", Larger, Hydro;
    /// Steady thrust along z0, T·cos α [N].
    ThrustAxialN = "thrust_axial_n", "N", Neither, Hydro;
    /// Steady thrust along x0, T·sin α (the vectored thrust) [N].
    ThrustLateralN = "thrust_lateral_n", "N", Neither, Hydro;
    /// Steady hydrodynamic torque on the propeller [N·m].
    HydroTorqueNm = "hydro_torque_nm", "N·m", Neither, Hydro;
    /// |Mean servo torque| holding the final α against the field [N·m].
    ServoHoldingTorqueNm = "servo_holding_torque_nm", "N·m", Smaller, Servo;
    /// Servo torque limit over `servo_torque_peak_nm` [-].
    ServoMargin = "servo_margin", "-", Larger, Servo;
    /// Total magnet volume N·t·l·h [m³].
    MagnetVolumeM3 = "magnet_volume_m3", "m³", Smaller, Mass;
    /// Total magnet mass [kg].
    MagnetMassKg = "magnet_mass_kg", "kg", Smaller, Mass;
    /// Steel mass of the carrier's pole pieces [kg].
    CarrierSteelMassKg = "carrier_steel_mass_kg", "kg", Smaller, Mass;
    /// Steel mass of the inner rotor (core and limbs) [kg].
    RotorSteelMassKg = "rotor_steel_mass_kg", "kg", Smaller, Mass;
    /// The inner rotor's moment of inertia about its own axis, from its geometry [kg·m²].
    RotorInertiaKgM2 = "rotor_inertia_kg_m2", "kg·m²", Smaller, Mass;
    /// Carrier's outer diameter (the envelope) [m].
    CarrierOuterDiameterM = "carrier_outer_diameter_m", "m", Smaller, Mass;
    /// Carrier's axial length along the motor axis (the envelope) [m].
    CarrierAxialLengthM = "carrier_axial_length_m", "m", Smaller, Mass;
    /// Slip torque over magnet mass [N·m/kg].
    TorqueDensityNmPerKg = "torque_density_nm_per_kg", "N·m/kg", Larger, Mass;
    /// Magnet mass times `magnet_cost_usd_per_kg` [USD].
    MagnetCostUsd = "magnet_cost_usd", "USD", Smaller, Mass;
}

/// Which way a metric is better (for the summary's rankings).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Better {
    /// Larger values are better.
    Larger,
    /// Smaller values are better.
    Smaller,
    /// No direction (a position, a component).
    Neither,
}

/// The group of code that computes a metric (`crate::evaluate::groups`, one function each).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub enum Group {
    /// Static metrics of the coupling law at the row's α.
    Statics,
    /// Magnet and steel flux densities (reluctance network only).
    Health,
    /// Speeds of the voltage-step run.
    Dynamic,
    /// The α-move run (servo sizing).
    Servo,
    /// The propeller in water (`[propeller.hydro]`).
    Hydro,
    /// Masses, envelope, torque density, cost (`[magnetics]`).
    Mass,
}

/// One row of the metric table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MetricInfo {
    /// The metric.
    pub metric: Metric,
    /// Column name in results (`stiffness_nm_per_rad`).
    pub name: &'static str,
    /// Unit (`N·m/rad`; `-` for a ratio or a flag).
    pub unit: &'static str,
    /// Which way is better.
    pub better: Better,
    /// The group that computes it.
    pub group: Group,
}

impl rmct_core::Named for Metric {
    const ALL: &'static [Self] = &Metric::ALL;
}

impl Metric {
    /// Every metric, in column order (the metric table's).
    pub const ALL: [Metric; METRICS.len()] = {
        let mut all = [Metric::StiffnessNmPerRad; METRICS.len()];
        let mut i = 0;
        while i < METRICS.len() {
            all[i] = METRICS[i].metric;
            i += 1;
        }
        all
    };

    /// The metric's row of the table.
    pub fn info(&self) -> &'static MetricInfo {
        // the table is in variant order (tested)
        &METRICS[*self as usize]
    }

    /// Column name: the table's (the serde name).
    pub fn name(&self) -> &'static str {
        self.info().name
    }

    /// Unit, as in the table.
    pub fn unit(&self) -> &'static str {
        self.info().unit
    }

    /// The group that computes it.
    pub fn group(&self) -> Group {
        self.info().group
    }

    /// Needs a dynamic simulation (the dynamic and servo groups).
    pub fn is_dynamic(&self) -> bool {
        matches!(self.group(), Group::Dynamic | Group::Servo)
    }

    /// Measured on the α-move run (`servo` module) rather than the voltage step.
    pub fn is_servo(&self) -> bool {
        self.group() == Group::Servo
    }

    /// A metric of the propeller in water (`[propeller.hydro]`): computed from the closed-form
    /// steady state (and, for `slips`, from the dynamic run when there is one); left out of the
    /// default metric list of a study whose base design has no `[propeller.hydro]`.
    pub fn is_hydro(&self) -> bool {
        self.group() == Group::Hydro
    }

    /// A metric of the bodies' geometry and materials (`[magnetics]`, `rmct_magnet::mass`):
    /// computed only when listed in `metrics.compute` (not in the default list).
    pub fn is_mass(&self) -> bool {
        self.group() == Group::Mass
    }

    /// Which way is better, for the summary: `Some(true)` larger, `Some(false)` smaller.
    pub fn larger_is_better(&self) -> Option<bool> {
        match self.info().better {
            Better::Larger => Some(true),
            Better::Smaller => Some(false),
            Better::Neither => None,
        }
    }
}

/// Sampling of the static metrics.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StaticOptions {
    /// Propeller-angle samples over one revolution (default 72).
    pub theta_h_steps: usize,
    /// Twist samples over one period for the pull-out scan (default 64).
    pub twist_steps: usize,
}

impl Default for StaticOptions {
    fn default() -> Self {
        Self {
            theta_h_steps: 72,
            twist_steps: 64,
        }
    }
}

/// Where a dynamic run's slip check and slip margin take a law's static metrics from: computed
/// with `options`, except at the α of `known`, whose metrics were computed already.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LawStatics {
    /// Sampling of the static metrics.
    pub options: StaticOptions,
    /// The law's static metrics at one α, computed with `options`.
    pub known: Option<KnownStatics>,
}

/// [`static_metrics`] of a coupling law at one α.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KnownStatics {
    /// α [rad].
    pub alpha_rad: f64,
    /// The metrics.
    pub metrics: StaticMetrics,
}

impl LawStatics {
    /// [`static_metrics`] of `law` at `alpha_rad`: the known ones at their α, else computed.
    pub fn at(&self, law: &dyn CouplingLaw, alpha_rad: f64) -> StaticMetrics {
        match self.known {
            Some(k) if k.alpha_rad == alpha_rad => k.metrics,
            _ => static_metrics(law, alpha_rad, &self.options),
        }
    }
}

/// The static metrics of one coupling at one α.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StaticMetrics {
    /// [N·m/rad]
    pub stiffness_nm_per_rad: f64,
    /// [N·m]
    pub slip_torque_nm: f64,
    /// [deg]
    pub pullout_twist_deg: f64,
    /// [%]
    pub torque_ripple_pct: f64,
}

/// Static metrics of `law` at `alpha_rad` (definitions in the module doc).
pub fn static_metrics(law: &dyn CouplingLaw, alpha_rad: f64, o: &StaticOptions) -> StaticMetrics {
    let m = o.theta_h_steps.max(1);
    let mut k_sum = 0.0;
    let mut pull = Vec::with_capacity(m);
    for j in 0..m {
        let th = 2.0 * PI * j as f64 / m as f64;
        k_sum += law.stiffness_nm_per_rad(&AngleState::from_twist(0.0, th, alpha_rad));
        pull.push(pullout(law, th, alpha_rad, o.twist_steps.max(4)));
    }
    summarise(k_sum, &pull)
}

/// The static metrics (same definitions, module doc) of a law that is expensive to evaluate
/// (`direct`: the reluctance network solved at each query), with a cheap interpolant of it
/// (`map`: a torque map) used only to find where the pull-out torque is:
/// - the law's θh-periodicity P = 2π/N at fixed twist (exact for the network: both rotors turn
///   one pitch) maps the M samples θh_j onto M/gcd-many distinct ones; each is evaluated once
///   (at α = 0 the network does not depend on θh: one);
/// - stiffness: `direct`'s central difference at twist 0 (across a step of the torque, the
///   median one-sided slope: [`stiffness_across_steps`]), once for θh_j and −θh_j (the mirror
///   symmetry T_h(δ, θh) = −T_h(−δ, −θh) makes it even in θh; the network holds it to 3·10⁻⁶,
///   `crates/magnet/tests/physics.rs`);
/// - pull-out at θh_j: the scan and golden section of [`static_metrics`] on `map`, at every
///   local peak of the scan within 12 % (`PEAK_CANDIDATE_FRACTION`) of its highest; for each, on
///   `direct`, the parabola through δ* and δ* ± h (h = P/64), first walked uphill by steps of h
///   while an end value beats the middle one, its vertex (clamped to [δ* − h, δ* + h])
///   evaluated; the largest direct value over all of them.
///
/// So stiffness, pull-out torque and ripple are the direct law's, to the parabola's error at
/// the peak (not the map's interpolation error); tested against [`static_metrics`] of the
/// direct law in `crates/study/tests/map_accuracy.rs`.
pub fn static_metrics_refined(
    map: &dyn CouplingLaw,
    direct: &dyn CouplingLaw,
    alpha_rad: f64,
    o: &StaticOptions,
) -> StaticMetrics {
    let m = o.theta_h_steps.max(1);
    let n = direct.pole_count().max(1) as usize;
    let period = direct.twist_period_rad();
    let mut peaks: std::collections::BTreeMap<usize, (f64, f64)> = Default::default();
    let mut stiffness: std::collections::BTreeMap<usize, f64> = Default::default();
    let mut k_sum = 0.0;
    let mut pull = Vec::with_capacity(m);
    for j in 0..m {
        // θh_j = 2πj/M reduced modulo the pitch, in units of 2π/(M·N)
        let key = if alpha_rad == 0.0 { 0 } else { (j * n) % m };
        // the stiffness is even in θh (the mirror (δ, θh) → (−δ, −θh) maps T_h onto −T_h):
        // θh_j and −θh_j share one central difference
        let k_key = key.min((m - key) % m);
        k_sum += *stiffness.entry(k_key).or_insert_with(|| {
            let th = 2.0 * PI * k_key as f64 / (m * n) as f64;
            stiffness_across_steps(map, direct, th, alpha_rad)
        });
        let &mut p = peaks.entry(key).or_insert_with(|| {
            let th = 2.0 * PI * key as f64 / (m * n) as f64;
            // every local peak of the map's scan near its highest (two humps of nearly equal
            // height are common, and the map's error can swap them) is refined on `direct`
            map_peaks(map, th, alpha_rad, o.twist_steps.max(4))
                .into_iter()
                .map(|d0| refine_peak(direct, th, alpha_rad, d0, period / 64.0))
                .fold(
                    (f64::NEG_INFINITY, 0.0),
                    |a, b| if b.0 > a.0 { b } else { a },
                )
        });
        pull.push(p);
    }
    summarise(k_sum, &pull)
}

/// Largest disagreement of `direct`'s central difference with the map's slope at twist 0, in
/// the map's slope (plus [`STEP_SUSPECT_FLOOR`]), before the central difference is taken for a
/// step in the torque: the map's interpolation error is a few per cent.
pub const STEP_SUSPECT_FRACTION: f64 = 0.5;
/// Absolute part of that disagreement [N·m/rad] (noise in a dead band, where both are ~0).
pub const STEP_SUSPECT_FLOOR: f64 = 1e-6;

/// `direct`'s stiffness at twist 0, θh = `th`: its central difference (step 10⁻⁵ rad,
/// [`CouplingLaw::stiffness_nm_per_rad`]), unless that disagrees with the smooth `map`'s slope
/// by more than [`STEP_SUSPECT_FRACTION`]: then a step of the torque lies inside ±10⁻⁵ rad (the
/// network's flux-tube construction has one wherever a limb edge crosses the boundary between two
/// stator faces, here at alignment; 3.7·10⁻⁴ N·m gave −18.7 N·m/rad against a slope of
/// 0.73 N·m/rad at 10⁻² rad), and the stiffness is the median of the four one-sided slopes over
/// [−2h, 2h], one of which holds the step.
fn stiffness_across_steps(
    map: &dyn CouplingLaw,
    direct: &dyn CouplingLaw,
    th: f64,
    alpha_rad: f64,
) -> f64 {
    let at = |d: f64| AngleState::from_twist(d, th, alpha_rad);
    let k = direct.stiffness_nm_per_rad(&at(0.0));
    let k_map = map.stiffness_nm_per_rad(&at(0.0));
    if !(k - k_map)
        .abs()
        .gt(&(STEP_SUSPECT_FRACTION * k_map.abs() + STEP_SUSPECT_FLOOR))
    {
        return k;
    }
    let h = 1e-5;
    let t: Vec<f64> = (-2..=2)
        .map(|i| direct.propeller_torque_nm(&at(i as f64 * h)))
        .collect();
    let mut slopes: Vec<f64> = t.windows(2).map(|w| (w[1] - w[0]) / h).collect();
    if slopes.iter().any(|s| !s.is_finite()) {
        return k;
    }
    slopes.sort_by(f64::total_cmp);
    0.5 * (slopes[1] + slopes[2])
}

/// The metrics from the stiffness sum over the M propeller angles and each angle's (pull-out
/// torque, its twist): mean stiffness, the lowest pull-out (slip torque and its twist) and the
/// ripple 100·(highest − lowest)/mean (module doc).
fn summarise(k_sum: f64, pull: &[(f64, f64)]) -> StaticMetrics {
    let m = pull.len();
    let &(slip, twist) = pull
        .iter()
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .expect("at least one sample");
    let hi = pull.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max);
    let mean = pull.iter().map(|p| p.0).sum::<f64>() / m as f64;
    StaticMetrics {
        stiffness_nm_per_rad: k_sum / m as f64,
        slip_torque_nm: slip,
        pullout_twist_deg: twist.to_degrees(),
        torque_ripple_pct: 100.0 * (hi - slip) / mean,
    }
}

/// Most steps of h that [`refine_peak`] walks uphill from the map's peak.
const MAX_PEAK_WALK: usize = 4;

/// (max T_h, its twist wrapped to (−P/2, P/2]) from `law` near `d0`: the parabola through
/// d0 − h, d0, d0 + h (first moved by steps of h, at most [`MAX_PEAK_WALK`], while an end
/// value exceeds the middle one) and its vertex (clamped to that interval), the best of the
/// four.
fn refine_peak(law: &dyn CouplingLaw, theta_h: f64, alpha: f64, d0: f64, h: f64) -> (f64, f64) {
    let t = |d: f64| law.propeller_torque_nm(&AngleState::from_twist(d, theta_h, alpha));
    let (mut fm, mut f0, mut fp) = (t(d0 - h), t(d0), t(d0 + h));
    // the map's peak may sit more than h from the law's: walk uphill (a few steps at most)
    let mut d0 = d0;
    for _ in 0..MAX_PEAK_WALK {
        if fp > f0 && fp >= fm {
            d0 += h;
            (fm, f0, fp) = (f0, fp, t(d0 + h));
        } else if fm > f0 && fm > fp {
            d0 -= h;
            (fm, f0, fp) = (t(d0 - h), fm, f0);
        } else {
            break;
        }
    }
    let mut best =
        [(fm, d0 - h), (f0, d0), (fp, d0 + h)]
            .into_iter()
            .fold(
                (f64::NEG_INFINITY, d0),
                |a, b| if b.0 > a.0 { b } else { a },
            );
    let curv = fm - 2.0 * f0 + fp;
    if curv < 0.0 {
        let dv = d0 + (0.5 * h * (fm - fp) / curv).clamp(-h, h);
        let fv = t(dv);
        if fv > best.0 {
            best = (fv, dv);
        }
    }
    let period = law.twist_period_rad();
    let wrapped = best.1 - period * ((best.1 / period) + 0.5).floor();
    (best.0, wrapped)
}

/// Natural frequency √(K/I)/2π [Hz] (eq. 19); 0 for K = 0 (a dead band), `None` unless K ≥ 0
/// and I > 0.
pub fn natural_freq_hz(stiffness_nm_per_rad: f64, inertia_kg_m2: f64) -> Option<f64> {
    (stiffness_nm_per_rad >= 0.0 && inertia_kg_m2 > 0.0)
        .then(|| (stiffness_nm_per_rad / inertia_kg_m2).sqrt() / (2.0 * PI))
}

/// Fraction of the scan's highest |T_h| within which a local peak of the map's scan is refined
/// on the direct law ([`static_metrics_refined`]): above the slice map's worst interpolation
/// error (9.9 % of the peak, docs/models.md), so the true highest peak is among them.
const PEAK_CANDIDATE_FRACTION: f64 = 0.12;

/// The twists of the local maxima of `law`'s T_h scan (`steps` samples over a period, circular)
/// within [`PEAK_CANDIDATE_FRACTION`] of the highest, each refined by golden section on `law`
/// (as in [`pullout`]), highest first.
fn map_peaks(law: &dyn CouplingLaw, theta_h: f64, alpha: f64, steps: usize) -> Vec<f64> {
    let period = law.twist_period_rad();
    let t = |d: f64| law.propeller_torque_nm(&AngleState::from_twist(d, theta_h, alpha));
    let h = period / steps as f64;
    let ds: Vec<f64> = (0..steps)
        .map(|i| -0.5 * period + (i as f64 + 0.5) * h)
        .collect();
    let vs: Vec<f64> = ds.iter().map(|&d| t(d)).collect();
    let best = vs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let floor = best - PEAK_CANDIDATE_FRACTION * best.abs();
    let mut cand: Vec<(f64, f64)> = (0..steps)
        .filter(|&i| {
            let (l, r) = (vs[(i + steps - 1) % steps], vs[(i + 1) % steps]);
            vs[i] >= floor && vs[i] >= l && vs[i] > r
        })
        .map(|i| golden_max(&t, ds[i] - h, ds[i] + h, (vs[i], ds[i])))
        .collect();
    if cand.is_empty() {
        // a flat scan: the first highest sample
        let i = vs.iter().position(|&v| v == best).unwrap_or(0);
        cand.push((vs[i], ds[i]));
    }
    cand.sort_by(|a, b| b.0.total_cmp(&a.0));
    cand.into_iter().map(|c| c.1).collect()
}

/// Golden-section maximisation of `t` on [a, b] to 1e-10 rad: (value, twist), or `start`
/// (value, twist) when that is higher.
pub fn golden_max(t: &dyn Fn(f64) -> f64, a: f64, b: f64, start: (f64, f64)) -> (f64, f64) {
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let (mut a, mut b) = (a, b);
    let mut c = b - g * (b - a);
    let mut d = a + g * (b - a);
    let (mut fc, mut fd) = (t(c), t(d));
    while b - a > 1e-10 {
        if fc > fd {
            b = d;
            (d, fd) = (c, fc);
            c = b - g * (b - a);
            fc = t(c);
        } else {
            a = c;
            (c, fc) = (d, fd);
            d = a + g * (b - a);
            fd = t(d);
        }
    }
    let x = 0.5 * (a + b);
    let v = t(x);
    if v >= start.0 {
        (v, x)
    } else {
        start
    }
}

/// (max_δ T_h, argmax δ wrapped to (−P/2, P/2]) at fixed θh and α.
fn pullout(law: &dyn CouplingLaw, theta_h: f64, alpha: f64, steps: usize) -> (f64, f64) {
    let period = law.twist_period_rad();
    let t = |d: f64| law.propeller_torque_nm(&AngleState::from_twist(d, theta_h, alpha));
    let h = period / steps as f64;
    let (mut best_d, mut best) = (0.0, f64::NEG_INFINITY);
    for i in 0..steps {
        let d = -0.5 * period + (i as f64 + 0.5) * h;
        let v = t(d);
        if v > best {
            (best_d, best) = (d, v);
        }
    }
    // golden-section refinement on [best_d − h, best_d + h]
    let (v, x) = golden_max(&t, best_d - h, best_d + h, (best, best_d));
    let wrapped = x - period * ((x / period) + 0.5).floor();
    (v, wrapped)
}

#[cfg(test)]
mod tests;
