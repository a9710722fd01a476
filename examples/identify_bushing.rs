//! Re-identifies the bushing friction coefficient μ of the rigid model: the μ for which the
//! steady speed at α (default 30°) is `--target-rpm` (default 100, the paper's Table V) below
//! the speed at α = 0, at `--voltage` (default 6.44 V), with the prototype's coupling
//! (`--coupling fem-fit` or `reluctance`). Prints μ, the loads the model knows at that state,
//! and, when μ is outside the plausible dry/boundary-lubricated range 0.05–0.5, the radial load
//! (and moment over the lever arm) the bushing would need at μ = 0.5 and 0.2.
//!
//! Then prints, at the identified μ, the steady speed lost at α = 0, 10, 20 and 30°.
//!
//! `cargo run --release --example identify_bushing -- --coupling reluctance`
use rmct_core::units::{deg_to_rad, rad_per_s_to_rpm, rpm_to_rad_per_s};
use rmct_core::Design;
use rmct_rigid::identify::steady_state;
use rmct_rigid::{identify_bushing_friction, RigidModel, RigidOptions};
use rmct_study::model::models::{build_coupling, CouplingKind};
use std::process::exit;

fn main() {
    let mut design_path = "geometry/chocron2014.toml".to_string();
    let (mut coupling, mut alpha_deg, mut voltage, mut target_rpm) =
        (CouplingKind::FemFit, 30.0, 6.44, 100.0);
    let mut args = std::env::args().skip(1);
    let bad = |flag: &str, msg: &str| -> ! {
        eprintln!("identify_bushing: {flag}: {msg}");
        exit(2)
    };
    while let Some(flag) = args.next() {
        let value = args.next().unwrap_or_else(|| bad(&flag, "missing value"));
        let num = || -> f64 {
            value
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .unwrap_or_else(|| bad(&flag, "expected a number"))
        };
        match flag.as_str() {
            "--design" => design_path = value.clone(),
            "--coupling" => coupling = value.parse().unwrap_or_else(|e: String| bad(&flag, &e)),
            "--alpha-deg" => alpha_deg = num(),
            "--voltage" => voltage = num(),
            "--target-rpm" => target_rpm = num(),
            _ => bad(
                &flag,
                "unknown flag (--design, --coupling, --alpha-deg, --voltage, --target-rpm)",
            ),
        }
    }
    let text = std::fs::read_to_string(&design_path)
        .unwrap_or_else(|e| bad("--design", &format!("{design_path}: {e}")));
    let design = Design::from_toml_str(&text)
        .unwrap_or_else(|e| bad("--design", &format!("{design_path}: {e}")));
    let law =
        build_coupling(&design, coupling).unwrap_or_else(|e| bad("--coupling", &e.to_string()));
    let id = identify_bushing_friction(
        &design,
        law.as_ref(),
        deg_to_rad(alpha_deg),
        voltage,
        rpm_to_rad_per_s(target_rpm),
        0.002,
        RigidOptions::default(),
    )
    .unwrap_or_else(|e| {
        eprintln!("identify_bushing: {e}");
        exit(1)
    });
    let lever = design.bushing.lever_arm_m.value;
    if (id.loss_rad_per_s - rpm_to_rad_per_s(target_rpm)).abs()
        > 0.05 * rpm_to_rad_per_s(target_rpm)
    {
        println!(
            "warning: the loss jumps at this mu (to {:.1} r/min): no mu gives the target; the \
             bisection bracketed a discontinuity (stick-slip or pull-out)",
            rad_per_s_to_rpm(id.loss_rad_per_s)
        );
    }
    let s = &id.at_alpha;
    println!(
        "coupling {}, alpha {alpha_deg} deg, {voltage} V, target loss {target_rpm} r/min",
        coupling.as_str()
    );
    println!(
        "mu = {:.4} (mu r / L = {:.4}), {} runs",
        id.friction_coefficient,
        id.friction_coefficient * design.bushing.radius_m.value / lever,
        id.runs
    );
    println!(
        "speed at 0: {:.2} r/min; loss at mu: {:.2} r/min; loss at mu = 0: {:.2} r/min",
        rad_per_s_to_rpm(id.reference_speed_rad_per_s),
        rad_per_s_to_rpm(id.loss_rad_per_s),
        rad_per_s_to_rpm(id.loss_without_load_friction_rad_per_s)
    );
    println!(
        "loads at alpha (means): radial {:.4} N, bushing friction {:.5} N.m, coupling transverse \
         moment {:.5} N.m, fork torque T_alpha {:.5} N.m",
        s.radial_load_n, s.bushing_friction_nm, s.transverse_moment_nm, s.fork_torque_nm
    );
    if !(0.05..=0.5).contains(&id.friction_coefficient) {
        for mu in [0.5, 0.2] {
            let f = id.radial_load_needed_n(mu);
            println!(
                "mu implausible: at mu = {mu} the bushing would need {f:.2} N of load, i.e. \
                 {:.2} N ({:.4} N.m over the lever arm) more than the model's loads",
                f - s.radial_load_n,
                (f - s.radial_load_n) * lever
            );
        }
    }
    let mut at_mu = design.clone();
    at_mu.bushing.friction_coefficient.value = id.friction_coefficient;
    let model = RigidModel::new(&at_mu, RigidOptions::default())
        .unwrap_or_else(|e| bad("--design", &e.to_string()));
    for a in [0.0, 10.0, 20.0, 30.0] {
        let s = steady_state(
            &model,
            law.as_ref(),
            deg_to_rad(a),
            voltage,
            id.reference_speed_rad_per_s,
        )
        .unwrap_or_else(|e| {
            eprintln!("identify_bushing: {e}");
            exit(1)
        });
        println!(
            "alpha {a:>4.1} deg: speed {:.1} r/min, lost {:.1} r/min, contact load {:.2} N, \
             bushing friction {:.4} N.m",
            rad_per_s_to_rpm(s.motor_speed_rad_per_s),
            rad_per_s_to_rpm(id.reference_speed_rad_per_s - s.motor_speed_rad_per_s),
            s.radial_load_n,
            s.bushing_friction_nm
        );
    }
}
