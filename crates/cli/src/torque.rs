//! `studies torque DESIGN`: static torque–twist curves.

use crate::{ensure_parent, parse_list};
use rmct_study::commands::csv_out;
use rmct_study::commands::torque::{summarize, torque_curves, TorqueRow};
use rmct_study::model::models::{build_coupling, CouplingKind};
use rmct_study::output::plot::{plot_torque_curves, Series};
use rmct_study::spec::design_file::load_design;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `studies torque`.
#[derive(clap::Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct TorqueArgs {
    /// Design file (e.g. geometry/chocron2014.toml).
    design: PathBuf,
    /// Coupling law: fem-fit (eq. 15), reluctance (network of the design's [magnetics]) or
    /// table (the design's [coupling_table] CSV, interpolated).
    #[arg(long, default_value_t = CouplingKind::FemFit)]
    coupling: CouplingKind,
    /// Reconfiguration angles α [deg], comma-separated.
    #[arg(long, default_value = "0", allow_hyphen_values = true)]
    alpha_deg: String,
    /// Propeller angles θh [deg], comma-separated.
    #[arg(long, default_value = "0", allow_hyphen_values = true)]
    theta_h_deg: String,
    /// Twist step [deg]; the twist spans one period, −180/N to +180/N.
    #[arg(long, default_value_t = 0.5)]
    step_deg: f64,
    #[command(flatten)]
    set: crate::SetOptions,
    #[command(flatten)]
    files: crate::FileOutputs,
}

fn curves(rows: &[TorqueRow], label: &str) -> Vec<Series> {
    let mut out: Vec<Series> = Vec::new();
    for r in rows {
        let name = format!("{label} α = {}°, θh = {}°", r.alpha_deg, r.theta_h_deg);
        match out.iter_mut().find(|s| s.label == name) {
            Some(s) => s.points.push((r.twist_deg, r.propeller_torque_nm)),
            None => out.push(Series {
                label: name,
                points: vec![(r.twist_deg, r.propeller_torque_nm)],
                dashed: false,
            }),
        }
    }
    out
}

pub fn execute(a: &TorqueArgs) -> anyhow::Result<ExitCode> {
    let alphas = parse_list("--alpha-deg", &a.alpha_deg)?;
    let thetas = parse_list("--theta-h-deg", &a.theta_h_deg)?;
    let loaded = load_design(&a.design, &a.set.overrides)?;
    crate::simulate::refuse_clashes(
        &loaded.design,
        &a.design,
        a.files.out.as_deref(),
        a.files.plot.as_deref(),
    )?;
    let law = match build_coupling(&loaded.design, a.coupling) {
        // a valid design the fast network cannot represent: the mesh level can
        Err(rmct_study::Error::Magnet(e @ rmct_magnet::Error::OutsideNetwork { .. })) => {
            eprintln!(
                "note: {e}; the curves come from the mesh level (medium mesh, seconds per pose)"
            );
            rmct_study::model::models::build_mesh_coupling(
                &loaded.design,
                rmct_magnet::MeshLevelSpec::Single(
                    rmct_study::model::models::MeshResolution::default_level(),
                ),
            )?
        }
        law => law?,
    };
    let rows = torque_curves(law.as_ref(), &alphas, &thetas, a.step_deg)?;
    crate::write_output(a.files.out.as_deref(), |w| csv_out::write_torque(w, &rows))?;
    for s in summarize(law.as_ref(), &rows) {
        eprintln!(
            "alpha = {} deg, theta_h = {} deg: peak propeller torque {:.4} N.m at twist {} deg, peak motor torque {:.4} N.m, stiffness at twist 0 {:.4} N.m/rad",
            s.alpha_deg, s.theta_h_deg, s.peak_propeller_torque_nm, s.peak_twist_deg, s.peak_motor_torque_nm, s.stiffness_nm_per_rad
        );
    }
    if let Some(path) = &a.files.plot {
        ensure_parent(path)?;
        let reference = if a.coupling == CouplingKind::FemFit {
            Vec::new()
        } else {
            let fit = loaded.design.fem_fit_law();
            curves(
                &torque_curves(&fit, &alphas, &thetas, a.step_deg)?,
                "FEM fit (eq. 15)",
            )
        };
        let title = format!("{}: coupling torque ({})", loaded.design.name, law.name());
        plot_torque_curves(path, &title, curves(&rows, law.name()), reference)?;
    }
    Ok(ExitCode::SUCCESS)
}
