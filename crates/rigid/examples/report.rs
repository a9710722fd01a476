//! Numbers of the rigid model: the rigid-vs-reduced table, the servo move, the ripple after
//! ring-down. Run with `cargo run --release -p rmct-rigid --example report` (about 1 minute;
//! `-- identify` for the bushing identification only).
#[path = "../tests/common/mod.rs"]
mod common;

use common::compare::cross_validate;
use common::{design, from_steady, RPM};
use rmct_core::AlphaProfile;
use rmct_rigid::{RigidModel, RigidOptions};

fn cross_validation_table() {
    let d = design();
    let alphas: Vec<f64> = [0.0, 10.0, 20.0, 30.0]
        .iter()
        .map(|a: &f64| a.to_radians())
        .collect();
    for load in [false, true] {
        let rows = cross_validate(
            &d,
            &d.fem_fit_law(),
            &alphas,
            &[4.0, 6.44, 9.0],
            4.0,
            RigidOptions {
                bushing_load_friction: load,
                ..RigidOptions::default()
            },
        )
        .unwrap();
        println!("bushing load friction {load}");
        println!("alpha_deg U_V  w_rigid_rpm w_red_rpm dw_rel  t63_rig t63_red dt_rel  I_rig I_red dI_rel  loss_rig_rpm loss_red_rpm  ripple_rig ripple_red dr_rel  F_N  Tb_mNm");
        for r in rows {
            println!(
                "{:5.1} {:5.2} {:9.2} {:9.2} {:+.2e} {:.4} {:.4} {:+.2e} {:.4} {:.4} {:+.2e} {:7.2} {:7.2} {:.4} {:.4} {:+.3} {:.3} {:.3}",
                r.alpha_rad.to_degrees(), r.voltage_v, r.rigid_final_speed_rad_per_s * RPM, r.reduced_final_speed_rad_per_s * RPM,
                r.final_speed_rel, r.rigid_rise_time_s, r.reduced_rise_time_s, r.rise_time_rel, r.rigid_current_a, r.reduced_current_a,
                r.current_rel, r.rigid_speed_loss_rad_per_s * RPM, r.reduced_speed_loss_rad_per_s * RPM, r.rigid_ripple_rad_per_s,
                r.reduced_ripple_rad_per_s, r.ripple_rel, r.rigid_radial_load_n, r.rigid_bushing_friction_nm * 1e3
            );
        }
    }
}

fn servo_step_numbers() {
    let d = design();
    let mut sc = from_steady(0.0, 0.25);
    sc.alpha = AlphaProfile::servo_move(0.0, 30f64.to_radians(), 0.1, &d.servo);
    sc.sample_interval_s = 1e-4;
    let run = RigidModel::new(&d, RigidOptions::default())
        .unwrap()
        .simulate_detailed(&d.fem_fit_law(), &sc)
        .unwrap();
    let peak = |f: &dyn Fn(usize) -> f64| {
        (0..run.diagnostics.len())
            .map(f)
            .fold(0.0, |m: f64, v| m.max(v.abs()))
    };
    let rig = peak(&|k| run.series.samples[k].servo_torque_nm);
    let e11 = peak(&|k| run.diagnostics[k].servo_eq11_nm);
    let f = peak(&|k| run.series.samples[k].bushing_radial_load_n.unwrap());
    let tb = peak(&|k| run.series.samples[k].bushing_friction_nm.unwrap());
    let wmin = (900..run.series.samples.len())
        .map(|k| run.series.samples[k].omega_h_rad_per_s)
        .fold(f64::MAX, f64::min);
    println!("servo peak rigid {rig:.5} N.m, eq.11 on same trajectory {e11:.5} N.m, rel {:+.3}; S3003 {:.2} N.m; peak radial load {f:.3} N, peak bushing friction {tb:.4} N.m, min propeller speed {:.1} r/min; final alpha {:.3} deg",
        (rig - e11) / e11, d.servo.max_torque_nm.value, wmin * RPM, run.series.last().unwrap().alpha_rad.to_degrees());
}

fn ripple_after_ring_down_numbers() {
    use rmct_core::Simulator;
    use rmct_reduced::{ReducedModel, ReducedOptions};
    let d = design();
    let law = d.fem_fit_law();
    let rigid = RigidModel::new(
        &d,
        RigidOptions {
            bushing_load_friction: false,
            ..RigidOptions::default()
        },
    )
    .unwrap();
    let reduced = ReducedModel::new(&d, ReducedOptions::default()).unwrap();
    for a in [10.0, 20.0, 30.0] {
        let sc = from_steady(a, 4.0);
        let (x, y) = (
            rigid.simulate(&law, &sc).unwrap(),
            reduced.simulate(&law, &sc).unwrap(),
        );
        let m = |t: &rmct_core::TimeSeries| t.mean(3.0, 4.0, |s| s.omega_m_rad_per_s);
        let r = |t: &rmct_core::TimeSeries| t.peak_to_peak(3.0, 4.0, |s| s.omega_h_rad_per_s);
        println!(
            "alpha {a}: mean {:.4} vs {:.4} r/min ({:+.1e}); ripple {:.4} vs {:.4} rad/s ({:+.3})",
            m(&x) * RPM,
            m(&y) * RPM,
            (m(&x) - m(&y)) / m(&y),
            r(&x),
            r(&y),
            (r(&x) - r(&y)) / r(&y)
        );
    }
}

/// μ for 100 r/min lost at 30°, 6.44 V: with the FEM fit's own fork torque, and with a
/// FEM-sized one added (T_α −0.108 N·m more at 30°, the 3-D FEM's magnitude).
fn identification_numbers() {
    use rmct_rigid::identify_bushing_friction;
    let d = design();
    let sized = common::ForkPull {
        inner: d.fem_fit_law(),
        k_nm: 0.25,
    };
    for (name, law) in [
        ("fem-fit", &d.fem_fit_law() as &dyn rmct_core::CouplingLaw),
        ("fem-fit + FEM-sized fork pull", &sized),
    ] {
        let id = identify_bushing_friction(
            &d,
            law,
            30f64.to_radians(),
            6.44,
            100.0 / RPM,
            0.002,
            RigidOptions::default(),
        )
        .unwrap();
        let s = &id.at_alpha;
        println!(
            "{name}: mu {:.4}, loss {:.2} r/min; radial {:.3} N, transverse {:.5} N.m, T_alpha {:.5} \
             N.m; radial needed at mu 0.5: {:.2} N",
            id.friction_coefficient,
            id.loss_rad_per_s * RPM,
            s.radial_load_n,
            s.transverse_moment_nm,
            s.fork_torque_nm,
            id.radial_load_needed_n(0.5)
        );
    }
}

fn main() {
    identification_numbers();
    if std::env::args().nth(1).as_deref() == Some("identify") {
        return;
    }
    cross_validation_table();
    servo_step_numbers();
    ripple_after_ring_down_numbers();
}
