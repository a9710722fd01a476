//! `[propeller.hydro]`: the propeller in water (open-water characteristics, operating point).
//!
//! Optional: without it the propeller has no hydrodynamic load (the prototype ran in air). The
//! open-water curves are the Wageningen B-series regression (Oosterveld & van Oossanen 1975)
//! from `blade_count`, `pitch_ratio` and `area_ratio`, or a K_T/K_Q(J) table file (`table`,
//! read at the edge by rmct-study). The diameter is in mm at the file edge.

use super::{check, positive_up_to, within, Param};
use crate::error::Error;
use serde::{Deserialize, Serialize};

/// Validity range of the B-series regression: blade count Z.
pub const BLADE_COUNT_RANGE: (u32, u32) = (2, 7);
/// Validity range of the B-series regression: pitch ratio P/D.
pub const PITCH_RATIO_RANGE: (f64, f64) = (0.5, 1.4);
/// Validity range of the B-series regression: expanded area ratio A_E/A_0.
pub const AREA_RATIO_RANGE: (f64, f64) = (0.3, 1.05);

/// `[propeller.hydro]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HydroDesign {
    /// Propeller diameter D [mm] (> 0).
    pub diameter_mm: Param,
    /// Blade count Z of the B-series propeller (2–7; not needed with `table`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub blade_count: Option<u32>,
    /// Pitch ratio P/D (0.5–1.4; not needed with `table`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pitch_ratio: Option<Param>,
    /// Expanded blade-area ratio A_E/A_0 (0.3–1.05; not needed with `table`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub area_ratio: Option<Param>,
    /// Water density ρ [kg/m³] (default 1025, sea water).
    #[serde(default = "default_density")]
    pub water_density_kg_m3: Param,
    /// Vehicle speed through the water V [m/s] (default 0: bollard / hovering).
    #[serde(default = "zero")]
    pub advance_speed_m_per_s: Param,
    /// Wake fraction w: the propeller's advance speed is V_a = V·(1 − w) (default 0).
    #[serde(default = "zero")]
    pub wake_fraction: Param,
    /// Apply the B-series Reynolds-number correction above R_n = 2·10⁶ (default false).
    #[serde(default)]
    pub reynolds_correction: bool,
    /// Kinematic viscosity of the water ν [m²/s], for R_n (default 1.19e-6, sea water 15 °C).
    #[serde(default = "default_viscosity")]
    pub kinematic_viscosity_m2_per_s: Param,
    /// CSV table of J, K_T, K_Q replacing the B-series (path relative to the design file).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub table: Option<String>,
    /// Backing thrust coefficient over the forward one, K_T,rev/K_T at the same J, for reversed
    /// rotation (n < 0) [-] (default 1: the forward curve mirrored).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reverse_thrust_ratio: Option<Param>,
    /// Backing torque coefficient over the forward one, K_Q,rev/K_Q, for n < 0 [-] (default 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reverse_torque_ratio: Option<Param>,
}

impl HydroDesign {
    /// Diameter D [m].
    pub fn diameter_m(&self) -> f64 {
        self.diameter_mm.value * 1e-3
    }

    /// (K_T,rev/K_T, K_Q,rev/K_Q) for reversed rotation: the design's, or (1, 1), the mirror.
    pub fn reverse_ratios(&self) -> (f64, f64) {
        let v = |p: &Option<Param>| p.as_ref().map_or(1.0, |p| p.value);
        (v(&self.reverse_thrust_ratio), v(&self.reverse_torque_ratio))
    }

    /// Advance speed of the water into the propeller V_a = V·(1 − w) [m/s].
    pub fn advance_speed_at_propeller_m_per_s(&self) -> f64 {
        self.advance_speed_m_per_s.value * (1.0 - self.wake_fraction.value)
    }

    /// Checks the section: diameter in (0, 2000] mm, density in [800, 1300] kg/m³,
    /// 0 ≤ V ≤ 30 m/s, 0 ≤ w < 1, viscosity in (0, 1e-3] m²/s, and — unless a table is given —
    /// the B-series parameters present and inside the regression's validity ranges (refused
    /// outside them: the polynomial extrapolates badly).
    pub fn validate(&self) -> Result<(), Error> {
        const P: &str = "propeller.hydro";
        positive_up_to(
            &format!("{P}.diameter_mm"),
            &self.diameter_mm,
            2000.0,
            "a thruster propeller; 2 m is a ship's",
        )?;
        within(
            &format!("{P}.water_density_kg_m3"),
            &self.water_density_kg_m3,
            800.0,
            1300.0,
            "fresh water 998, sea water 1025",
        )?;
        within(
            &format!("{P}.advance_speed_m_per_s"),
            &self.advance_speed_m_per_s,
            0.0,
            30.0,
            "an AUV cruises at 1-3 m/s",
        )?;
        check(
            &format!("{P}.wake_fraction"),
            &self.wake_fraction,
            |w| (0.0..1.0).contains(&w),
            "in [0, 1)",
        )?;
        positive_up_to(
            &format!("{P}.kinematic_viscosity_m2_per_s"),
            &self.kinematic_viscosity_m2_per_s,
            1e-3,
            "water 1.0e-6 at 20 °C",
        )?;
        for (key, p) in [
            ("reverse_thrust_ratio", &self.reverse_thrust_ratio),
            ("reverse_torque_ratio", &self.reverse_torque_ratio),
        ] {
            if let Some(p) = p {
                check(
                    &format!("{P}.{key}"),
                    p,
                    |r| r > 0.0 && r <= 1.5,
                    "in (0, 1.5]: a backing propeller pushes and loads with the forward signs \
                     reversed, at 60-80 % of the forward coefficients for a B-series",
                )?;
            }
        }
        if let Some(t) = &self.table {
            if t.trim().is_empty() {
                return Err(Error::invalid(
                    format!("{P}.table"),
                    "must name a CSV file (J, K_T, K_Q)",
                ));
            }
            return Ok(());
        }
        let missing = |k: &str| {
            Error::invalid(
                format!("{P}.{k}"),
                "is required for the Wageningen B-series (or give `table`)",
            )
        };
        let z = self.blade_count.ok_or_else(|| missing("blade_count"))?;
        let (z0, z1) = BLADE_COUNT_RANGE;
        if !(z0..=z1).contains(&z) {
            return Err(Error::invalid(
                format!("{P}.blade_count"),
                format!(
                    "must be between {z0} and {z1} (validity range of the Wageningen B-series; refused), got {z}"
                ),
            ));
        }
        let pd = self
            .pitch_ratio
            .as_ref()
            .ok_or_else(|| missing("pitch_ratio"))?;
        let (a, b) = PITCH_RATIO_RANGE;
        check(
            &format!("{P}.pitch_ratio"),
            pd,
            |v| (a..=b).contains(&v),
            &format!("in [{a}, {b}] (validity range of the Wageningen B-series; refused)"),
        )?;
        let ae = self
            .area_ratio
            .as_ref()
            .ok_or_else(|| missing("area_ratio"))?;
        let (a, b) = AREA_RATIO_RANGE;
        check(
            &format!("{P}.area_ratio"),
            ae,
            |v| (a..=b).contains(&v),
            &format!("in [{a}, {b}] (validity range of the Wageningen B-series; refused)"),
        )
    }
}

fn zero() -> Param {
    Param::new(0.0)
}
fn default_density() -> Param {
    Param::new(1025.0)
}
fn default_viscosity() -> Param {
    Param::new(1.19e-6)
}

#[cfg(test)]
mod tests {
    use crate::{Design, ErrorKind};

    const BASE: &str = include_str!("../../../../geometry/chocron2014.toml");

    fn with_hydro(body: &str) -> Result<Design, crate::Error> {
        let text = BASE.replace(
            "[fork]\n",
            &format!("[propeller.hydro]\n{body}\n\n[fork]\n"),
        );
        Design::from_toml_str(&text)
    }

    fn key_of(e: &crate::Error) -> String {
        match e.kind() {
            ErrorKind::Invalid { key, line, .. } => format!("{key}@{}", line.unwrap_or(0)),
            k => format!("{k:?}"),
        }
    }

    #[test]
    fn a_b4_70_propeller_reads_with_defaults() {
        let d =
            with_hydro("diameter_mm = 80\nblade_count = 4\npitch_ratio = 1.0\narea_ratio = 0.7")
                .unwrap();
        let h = d.propeller.hydro.as_ref().unwrap();
        assert_eq!(h.diameter_m(), 0.08);
        assert_eq!(h.water_density_kg_m3.value, 1025.0);
        assert_eq!(h.advance_speed_at_propeller_m_per_s(), 0.0);
    }

    #[test]
    fn bad_inputs_name_their_key() {
        let e =
            with_hydro("diameter_mm = -80\nblade_count = 4\npitch_ratio = 1.0\narea_ratio = 0.7")
                .unwrap_err();
        assert!(
            key_of(&e).starts_with("propeller.hydro.diameter_mm@"),
            "{e}"
        );
        assert!(e.line().is_some(), "{e}");
        let e =
            with_hydro("diameter_mm = 80\nblade_count = 1\npitch_ratio = 1.0\narea_ratio = 0.7")
                .unwrap_err();
        assert!(key_of(&e).starts_with("propeller.hydro.blade_count"), "{e}");
        assert!(e.to_string().contains("between 2 and 7"), "{e}");
        let e =
            with_hydro("diameter_mm = 80\nblade_count = 4\npitch_ratio = 1.6\narea_ratio = 0.7")
                .unwrap_err();
        assert!(e.to_string().contains("refused"), "{e}");
        let e = with_hydro("diameter_mm = 80\nblade_count = 4\npitch_ratio = 1.0").unwrap_err();
        assert!(key_of(&e).starts_with("propeller.hydro.area_ratio"), "{e}");
        // a table replaces the B-series parameters
        assert!(with_hydro("diameter_mm = 80\ntable = \"kt_kq.csv\"").is_ok());
    }
}
