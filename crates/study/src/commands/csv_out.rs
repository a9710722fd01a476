//! CSV writers for time series and torque curves: one header line, units in the column names,
//! numbers in Rust's shortest round-trip form (deterministic, full precision).

use crate::commands::torque::TorqueRow;
use rmct_core::units::{rad_per_s_to_rpm, rad_to_deg};
use rmct_core::TimeSeries;
use std::io::{self, Write};

pub use crate::number::{fmt_f64, push_f64};

/// Columns of `studies simulate` output.
pub const TIMESERIES_COLUMNS: &[&str] = &[
    "t_s",
    "omega_m_rpm",
    "omega_h_rpm",
    "current_a",
    "alpha_deg",
    "twist_deg",
    "coupling_torque_nm",
    "propeller_torque_nm",
    "servo_torque_nm",
    "servo_torque_eq11_nm",
    "bushing_radial_load_n",
    "bushing_friction_nm",
    "thrust_n",
    "thrust_axial_n",
    "thrust_lateral_n",
    "hydro_torque_nm",
];

/// Writes a time series. `coupling_torque_nm` is the torque the coupling transmits from the motor
/// (−T_m: positive when driving the propeller); `propeller_torque_nm` the torque on the propeller
/// about z3; `servo_torque_nm` what the servo must deliver (holding torque included) and
/// `servo_torque_eq11_nm` eq. 11 as printed on the same trajectory. Bushing columns are empty
/// for models without a bushing.
pub fn write_timeseries<W: Write>(mut w: W, ts: &TimeSeries) -> io::Result<()> {
    writeln!(w, "{}", TIMESERIES_COLUMNS.join(","))?;
    // one reused line buffer: no allocation per number (the formatting dominates a long run)
    let mut line = String::with_capacity(400);
    for s in &ts.samples {
        line.clear();
        let values = [
            Some(s.t_s),
            Some(rad_per_s_to_rpm(s.omega_m_rad_per_s)),
            Some(rad_per_s_to_rpm(s.omega_h_rad_per_s)),
            Some(s.current_a),
            Some(rad_to_deg(s.alpha_rad)),
            Some(rad_to_deg(s.twist_rad())),
            Some(-s.motor_coupling_torque_nm),
            Some(s.propeller_coupling_torque_nm),
            Some(s.servo_torque_nm),
            Some(s.servo_torque_eq11_nm),
            s.bushing_radial_load_n,
            s.bushing_friction_nm,
            Some(s.thrust_n),
            Some(s.thrust_axial_n),
            Some(s.thrust_lateral_n),
            Some(s.hydro_torque_nm),
        ];
        debug_assert_eq!(values.len(), TIMESERIES_COLUMNS.len());
        for (i, v) in values.iter().enumerate() {
            if i > 0 {
                line.push(',');
            }
            if let Some(v) = v {
                push_f64(&mut line, *v);
            }
        }
        line.push('\n');
        w.write_all(line.as_bytes())?;
    }
    w.flush()
}

/// Columns of `studies torque` output.
pub const TORQUE_COLUMNS: &[&str] = &[
    "alpha_deg",
    "theta_h_deg",
    "twist_deg",
    "motor_torque_nm",
    "propeller_torque_nm",
    "fork_torque_nm",
];

/// Writes torque–twist rows.
pub fn write_torque<W: Write>(mut w: W, rows: &[TorqueRow]) -> io::Result<()> {
    writeln!(w, "{}", TORQUE_COLUMNS.join(","))?;
    for r in rows {
        writeln!(
            w,
            "{},{},{},{},{},{}",
            fmt_f64(r.alpha_deg),
            fmt_f64(r.theta_h_deg),
            fmt_f64(r.twist_deg),
            fmt_f64(r.motor_torque_nm),
            fmt_f64(r.propeller_torque_nm),
            fmt_f64(r.fork_torque_nm)
        )?;
    }
    w.flush()
}
