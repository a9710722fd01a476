//! `[magnetics]`: magnet, pole-piece and limb geometry for the reluctance network.
//!
//! Topology (paper §II, Figs. 2–3): N magnets, magnetised tangentially and alternately, sit
//! between N trapezoidal steel pole pieces on the outer carrier (flux-concentrating: every pole
//! piece collects the flux of its two neighbours, so the poles alternate N/S). The spherical inner
//! rotor carries N steel limbs; each limb tip is a patch of the sphere of radius
//! `sphere_radius_mm`, `limb_span_deg` wide and `limb_height_mm` high along the propeller axis,
//! standing `sphere_radius_mm − core_radius_mm` proud of the core. The pole faces are a band of
//! the sphere of radius `sphere_radius_mm + air_gap_mm`, `pole_height_mm` high along the motor
//! axis (the carrier's "circular edge" of §II), so the gap does not change with α.
//!
//! Lengths are in mm and angles in degrees at the file edge (named `_mm`, `_deg`); the network
//! converts them to SI.

use super::{check, num, positive, shown, validate_pole_count, within, Param};
use crate::error::Error;
use serde::{Deserialize, Serialize};

/// Smallest air gap, as a fraction of the sphere radius (0.1 mm at the prototype's 20 mm).
pub const GAP_MIN_PER_RADIUS: f64 = 0.005;
/// Largest air gap, as a fraction of the sphere radius (10 mm at the prototype's 20 mm).
pub const GAP_MAX_PER_RADIUS: f64 = 0.5;
/// Largest remanence, alone or times the leakage factor [T] (NdFeB N52: 1.43 T).
pub const MAX_REMANENCE_T: f64 = 1.6;
/// Smallest remanence [T]: the weakest permanent magnets (bonded and flexible ferrite sheets)
/// have 0.1-0.2 T; below 0.05 T a "magnet" drives no coupling.
pub const MIN_REMANENCE_T: f64 = 0.05;
/// Largest flux leakage factor: 1 is no leakage; the margin above 1 leaves room for calibrating
/// a network that over-counts its leakage paths.
pub const MAX_LEAKAGE_FACTOR: f64 = 1.5;

/// Magnetic geometry and materials of the coupling.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MagneticsDesign {
    /// Number of magnets = pole pieces = limbs N (even, 2–24).
    pub pole_count: u32,
    /// Radius of the limb tips (the sphere) R_s [mm].
    pub sphere_radius_mm: Param,
    /// Radius of the rotor core the limbs stand on [mm] (< sphere radius).
    pub core_radius_mm: Param,
    /// Angular width of a limb tip, about the propeller axis [deg] (< pitch 360/N).
    pub limb_span_deg: Param,
    /// Height of a limb along the propeller axis [mm].
    pub limb_height_mm: Param,
    /// Radial air gap between limb tips and pole faces, wall included [mm] (> 0).
    pub air_gap_mm: Param,
    /// Radial length of the pole pieces, from the pole face outwards [mm].
    pub pole_radial_length_mm: Param,
    /// Height of the pole pieces (and carrier) along the motor axis [mm].
    pub pole_height_mm: Param,
    /// Magnet thickness along the (tangential) magnetisation [mm].
    pub magnet_thickness_mm: Param,
    /// Magnet length in the radial direction [mm] (≤ pole radial length).
    pub magnet_radial_length_mm: Param,
    /// Magnet height along the motor axis [mm].
    pub magnet_height_mm: Param,
    /// Remanence B_r at the reference temperature [T].
    pub remanence_t: Param,
    /// Recoil relative permeability μ_rec (NdFeB ≈ 1.05).
    pub recoil_permeability: Param,
    /// Temperature coefficient of B_r [%/K] (NdFeB −0.10 to −0.12).
    pub remanence_temp_coeff_pct_per_k: Param,
    /// Temperature at which B_r is given [°C].
    #[serde(default = "default_reference_temperature")]
    pub reference_temperature_c: Param,
    /// Operating temperature of the magnets [°C].
    #[serde(default = "default_reference_temperature")]
    pub temperature_c: Param,
    /// Factor on the magnets' flux source (1 = none): a user knob (e.g. magnets below their
    /// datasheet remanence). The network models the leakage paths from the geometry; no bundled
    /// design sets it.
    #[serde(default = "one")]
    pub flux_leakage_factor: Param,
    /// Steel of the pole pieces and the inner rotor.
    #[serde(default)]
    pub steel: SteelDesign,
}

/// How the steel's relative permeability is modelled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum SteelModel {
    /// Constant μr (linear steel).
    Constant,
    /// Roschke fit μr(B) = 1 + (μi − 1 + c_a·b)/(1 + c_b·b + bⁿ), b = |B|/B_μmax.
    #[default]
    Roschke,
}

impl crate::names::Named for SteelModel {
    const ALL: &'static [Self] = &[SteelModel::Constant, SteelModel::Roschke];
}

/// Steel permeability; defaults are AISI 430 / X6Cr17 (Roschke fit, docs/references.md §2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SteelDesign {
    /// `constant` or `roschke` (default).
    #[serde(default)]
    pub model: SteelModel,
    /// μr of the `constant` model (default 1000).
    #[serde(default = "default_mu_r")]
    pub relative_permeability: Param,
    /// Roschke μ_i (AISI 430: 274).
    #[serde(default = "default_mu_i")]
    pub initial_permeability: Param,
    /// Roschke B_μmax [T] (AISI 430: 1.1).
    #[serde(default = "default_b_mu_max")]
    pub b_mu_max_t: Param,
    /// Roschke c_a (AISI 430: 970).
    #[serde(default = "default_c_a")]
    pub c_a: Param,
    /// Roschke c_b (AISI 430: 1.2).
    #[serde(default = "default_c_b")]
    pub c_b: Param,
    /// Roschke exponent n (AISI 430: 8.3).
    #[serde(default = "default_n")]
    pub n: Param,
}

fn aisi(v: f64) -> Param {
    Param::sourced(
        v,
        "AISI 430 Roschke fit (docs/references.md §2, Modelica material library)",
    )
}
fn default_mu_r() -> Param {
    Param::new(1000.0)
}
fn default_mu_i() -> Param {
    aisi(274.0)
}
fn default_b_mu_max() -> Param {
    aisi(1.1)
}
fn default_c_a() -> Param {
    aisi(970.0)
}
fn default_c_b() -> Param {
    aisi(1.2)
}
fn default_n() -> Param {
    aisi(8.3)
}
fn default_reference_temperature() -> Param {
    Param::new(20.0)
}
fn one() -> Param {
    Param::new(1.0)
}

impl Default for SteelDesign {
    fn default() -> Self {
        Self {
            model: SteelModel::Roschke,
            relative_permeability: default_mu_r(),
            initial_permeability: default_mu_i(),
            b_mu_max_t: default_b_mu_max(),
            c_a: default_c_a(),
            c_b: default_c_b(),
            n: default_n(),
        }
    }
}

impl SteelDesign {
    /// Upper bounds of the material constants (the lower ones are in [`SteelDesign::validate`]).
    pub fn validate_ranges(&self) -> Result<(), Error> {
        let k = |f: &str| format!("magnetics.steel.{f}");
        let why = "relative permeabilities of soft steels and nickel alloys stay below 1e6";
        within(
            &k("relative_permeability"),
            &self.relative_permeability,
            1.0,
            1e6,
            why,
        )?;
        within(
            &k("initial_permeability"),
            &self.initial_permeability,
            1.0,
            1e6,
            why,
        )?;
        within(
            &k("b_mu_max_t"),
            &self.b_mu_max_t,
            0.0,
            3.0,
            "T; steels saturate near 2 T",
        )?;
        within(&k("c_a"), &self.c_a, 0.0, 1e7, "Roschke fit coefficient")?;
        within(&k("c_b"), &self.c_b, 0.0, 1e7, "Roschke fit coefficient")?;
        within(&k("n"), &self.n, 1.0, 100.0, "Roschke fit exponent")
    }

    /// Checks the material constants.
    pub fn validate(&self) -> Result<(), Error> {
        let k = |f: &str| format!("magnetics.steel.{f}");
        check(
            &k("relative_permeability"),
            &self.relative_permeability,
            |v| v >= 1.0,
            ">= 1",
        )?;
        check(
            &k("initial_permeability"),
            &self.initial_permeability,
            |v| v >= 1.0,
            ">= 1",
        )?;
        positive(&k("b_mu_max_t"), &self.b_mu_max_t)?;
        check(&k("c_a"), &self.c_a, |v| v >= 0.0, ">= 0")?;
        check(&k("c_b"), &self.c_b, |v| v >= 0.0, ">= 0")?;
        check(&k("n"), &self.n, |v| v > 1.0, "> 1")
    }
}

impl MagneticsDesign {
    /// Pitch 2π/N [rad].
    pub fn pitch_rad(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.pole_count as f64
    }

    /// Angular width of a pole face at the pole-face radius [rad]: the pitch minus the angle the
    /// magnet's thickness subtends there, 2·asin(t/(2·R_i)).
    pub fn pole_face_span_rad(&self) -> f64 {
        let ri = self.sphere_radius_mm.value + self.air_gap_mm.value;
        let x = (self.magnet_thickness_mm.value / (2.0 * ri)).min(1.0);
        self.pitch_rad() - 2.0 * x.asin()
    }

    /// Checks the geometry; the error names the key at fault.
    pub fn validate(&self) -> Result<(), Error> {
        validate_pole_count("magnetics.pole_count", self.pole_count)?;
        let m = "magnetics.";
        for (key, p) in [
            ("sphere_radius_mm", &self.sphere_radius_mm),
            ("core_radius_mm", &self.core_radius_mm),
            ("limb_span_deg", &self.limb_span_deg),
            ("limb_height_mm", &self.limb_height_mm),
            ("air_gap_mm", &self.air_gap_mm),
            ("pole_radial_length_mm", &self.pole_radial_length_mm),
            ("pole_height_mm", &self.pole_height_mm),
            ("magnet_thickness_mm", &self.magnet_thickness_mm),
            ("magnet_radial_length_mm", &self.magnet_radial_length_mm),
            ("magnet_height_mm", &self.magnet_height_mm),
            ("remanence_t", &self.remanence_t),
            ("flux_leakage_factor", &self.flux_leakage_factor),
        ] {
            positive(&format!("{m}{key}"), p)?;
        }
        check(
            "magnetics.recoil_permeability",
            &self.recoil_permeability,
            |v| v >= 1.0,
            ">= 1",
        )?;
        for (key, p) in [
            (
                "remanence_temp_coeff_pct_per_k",
                &self.remanence_temp_coeff_pct_per_k,
            ),
            ("reference_temperature_c", &self.reference_temperature_c),
            ("temperature_c", &self.temperature_c),
        ] {
            check(&format!("{m}{key}"), p, |_| true, "finite")?;
        }
        let rs = self.sphere_radius_mm.value;
        let ri = rs + self.air_gap_mm.value;
        if self.core_radius_mm.value >= rs {
            return Err(Error::invalid(
                "magnetics.core_radius_mm",
                format!(
                    "must be smaller than sphere_radius_mm = {rs} (the limbs stand on the core)"
                ),
            ));
        }
        let pitch_deg = 360.0 / self.pole_count as f64;
        if self.limb_span_deg.value >= pitch_deg {
            return Err(Error::invalid(
                "magnetics.limb_span_deg",
                format!(
                    "limbs wider than the pitch: {} deg >= 360/N = {pitch_deg} deg, so that \
                     neighbouring limbs would touch and merge into one steel ring",
                    self.limb_span_deg.value
                ),
            ));
        }
        if self.limb_height_mm.value >= 1.6 * rs {
            return Err(Error::invalid(
                "magnetics.limb_height_mm",
                format!("must be < 1.6 x sphere_radius_mm = {} mm", 1.6 * rs),
            ));
        }
        if self.pole_height_mm.value >= 1.6 * ri {
            return Err(Error::invalid(
                "magnetics.pole_height_mm",
                format!(
                    "must be < 1.6 x pole-face radius (sphere radius + gap) = {} mm",
                    1.6 * ri
                ),
            ));
        }
        let chord = 2.0 * ri * (std::f64::consts::PI / self.pole_count as f64).sin();
        if self.magnet_thickness_mm.value >= 0.9 * chord {
            return Err(Error::invalid(
                "magnetics.magnet_thickness_mm",
                format!(
                    "magnets overlap: {} mm leaves no pole face between magnets at the pole-face \
                     radius (pitch chord {chord:.3} mm; at most 90 % of it)",
                    self.magnet_thickness_mm.value
                ),
            ));
        }
        if self.magnet_radial_length_mm.value > self.pole_radial_length_mm.value {
            return Err(Error::invalid(
                "magnetics.magnet_radial_length_mm",
                format!(
                    "must not exceed pole_radial_length_mm = {}",
                    self.pole_radial_length_mm.value
                ),
            ));
        }
        if self.magnet_height_mm.value > self.pole_height_mm.value {
            return Err(Error::invalid(
                "magnetics.magnet_height_mm",
                format!(
                    "must not exceed pole_height_mm = {}",
                    self.pole_height_mm.value
                ),
            ));
        }
        self.validate_ranges()?;
        if self.remanence_factor() <= 0.0 {
            return Err(Error::invalid(
                "magnetics.temperature_c",
                "the temperature coefficient leaves no remanence at this temperature",
            ));
        }
        self.steel.validate()
    }

    /// Plausibility and validity ranges beyond positivity (docs/design-file.md, `[magnetics]`):
    /// the scale of the sphere, the gap against the sphere radius, magnet data within what
    /// permanent magnets reach (docs/references.md §2). A limb tip may be wider than the pole
    /// face (it then reaches over the magnets): the fast reluctance network cannot represent
    /// that (`rmct_magnet::Error::OutsideNetwork`), the mesh level can.
    pub fn validate_ranges(&self) -> Result<(), Error> {
        let m = |k: &str| format!("magnetics.{k}");
        within(
            &m("sphere_radius_mm"),
            &self.sphere_radius_mm,
            1.0,
            1000.0,
            "mm; couplings from 2 mm to 2 m across",
        )?;
        let rs = self.sphere_radius_mm.value;
        let (gap_lo, gap_hi) = (GAP_MIN_PER_RADIUS * rs, GAP_MAX_PER_RADIUS * rs);
        if !(gap_lo..=gap_hi).contains(&self.air_gap_mm.value) {
            return Err(Error::invalid(
                m("air_gap_mm"),
                format!(
                    "must be in [{}, {}] mm, {} % to {} % of sphere_radius_mm = {rs} mm, got {}: \
                     a thinner gap leaves no room for the running clearance and the wall, and its \
                     permeance swamps the steel's (the network becomes singular); a wider one is \
                     no longer a thin gap between concentric spheres, which the flux tubes assume",
                    num(gap_lo),
                    num(gap_hi),
                    GAP_MIN_PER_RADIUS * 100.0,
                    GAP_MAX_PER_RADIUS * 100.0,
                    shown(self.air_gap_mm.value)
                ),
            ));
        }
        within(
            &m("pole_radial_length_mm"),
            &self.pole_radial_length_mm,
            0.0,
            10.0 * rs,
            "mm, at most 10 x sphere_radius_mm",
        )?;
        within(
            &m("remanence_t"),
            &self.remanence_t,
            MIN_REMANENCE_T,
            MAX_REMANENCE_T,
            "T; no permanent magnet exceeds 1.5 T (sintered NdFeB N52: 1.43 T), and the weakest \
             (flexible ferrite, 0.1-0.2 T) exceed 0.05 T",
        )?;
        within(
            &m("recoil_permeability"),
            &self.recoil_permeability,
            1.0,
            10.0,
            "rare-earth and ferrite magnets 1.0-1.2",
        )?;
        within(
            &m("remanence_temp_coeff_pct_per_k"),
            &self.remanence_temp_coeff_pct_per_k,
            -1.0,
            1.0,
            "%/K; NdFeB -0.10 to -0.12, ferrite -0.2",
        )?;
        for (key, p) in [
            ("reference_temperature_c", &self.reference_temperature_c),
            ("temperature_c", &self.temperature_c),
        ] {
            within(
                &m(key),
                p,
                -100.0,
                350.0,
                "°C; the working range of permanent magnets (NdFeB loses its magnetisation near \
                 its 310 °C Curie point)",
            )?;
        }
        within(
            &m("flux_leakage_factor"),
            &self.flux_leakage_factor,
            1e-3,
            MAX_LEAKAGE_FACTOR,
            "1 = no leakage; it lumps the flux lost to 3-D leakage, so it is at most 1, with a \
             margin to 1.5 for calibrating a network that over-counts its own leakage paths",
        )?;
        let b_t = self.flux_leakage_factor.value * self.remanence_t.value * self.remanence_factor();
        if b_t > MAX_REMANENCE_T {
            return Err(Error::invalid(
                m("flux_leakage_factor"),
                format!(
                    "the magnets' effective remanence flux_leakage_factor x remanence_t x \
                     temperature factor = {b_t:.3} T exceeds {MAX_REMANENCE_T} T, more than any \
                     permanent magnet gives"
                ),
            ));
        }
        self.steel.validate_ranges()
    }

    /// B_r(T)/B_r(T_ref) = 1 + (c/100)·(T − T_ref).
    pub fn remanence_factor(&self) -> f64 {
        1.0 + self.remanence_temp_coeff_pct_per_k.value / 100.0
            * (self.temperature_c.value - self.reference_temperature_c.value)
    }
}
