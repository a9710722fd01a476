//! `studies compare A B`: two coupling laws, or a law against a torque table (CSV).

use crate::{ensure_parent, parse_list};
use rmct_study::compare::{compare, grid_poses, plot_overlay, to_markdown, write_points_csv, Side};
use rmct_study::design_file::load_design;
use rmct_study::models::{build_coupling, CouplingKind};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Arguments of `studies compare`.
#[derive(clap::Args, Debug)]
pub struct CompareArgs {
    /// Reference: a design file (with --coupling-a) or a torque table (.csv).
    a: PathBuf,
    /// Candidate: a design file (with --coupling-b) or a torque table (.csv).
    b: PathBuf,
    /// Coupling law of A when it is a design: fem-fit, reluctance or table.
    #[arg(long, default_value_t = CouplingKind::FemFit)]
    coupling_a: CouplingKind,
    /// Coupling law of B when it is a design: fem-fit, reluctance or table.
    #[arg(long, default_value_t = CouplingKind::FemFit)]
    coupling_b: CouplingKind,
    /// Grid α [deg], comma-separated (when neither side is a table file).
    #[arg(long, default_value = "0,30", allow_hyphen_values = true)]
    alpha_deg: String,
    /// Grid θh [deg], comma-separated (when neither side is a table file).
    #[arg(long, default_value = "0", allow_hyphen_values = true)]
    theta_h_deg: String,
    /// Grid twist step [deg], twist from 0 to 180/N (when neither side is a table file).
    #[arg(long, default_value_t = 2.5)]
    step_deg: f64,
    /// Directory for compare.csv (per pose), compare.md (summary) and compare.svg (overlay).
    #[arg(long)]
    out_dir: Option<PathBuf>,
}

fn side(path: &Path, kind: CouplingKind) -> anyhow::Result<Side> {
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("csv"))
    {
        return Ok(Side::table(path)?);
    }
    let loaded = load_design(path, &[])?;
    Ok(Side::Law {
        label: format!("{} ({})", loaded.design.name, kind.as_str()),
        law: build_coupling(&loaded.design, kind)?,
    })
}

pub fn execute(a: &CompareArgs) -> anyhow::Result<ExitCode> {
    let reference = side(&a.a, a.coupling_a)?;
    let candidate = side(&a.b, a.coupling_b)?;
    let poses = match (reference.poses(), candidate.poses()) {
        (Some(p), _) | (None, Some(p)) => p,
        (None, None) => {
            let Side::Law { law, .. } = &reference else {
                unreachable!("a side without poses is a law")
            };
            let alphas = parse_list("--alpha-deg", &a.alpha_deg)?;
            for &x in &alphas {
                for s in [&reference, &candidate] {
                    if let Side::Law { law, .. } = s {
                        rmct_study::models::check_alpha_range(
                            law.as_ref(),
                            x.to_radians(),
                            "--alpha-deg",
                        )?;
                    }
                }
            }
            let thetas = parse_list("--theta-h-deg", &a.theta_h_deg)?;
            grid_poses(&alphas, &thetas, a.step_deg, law.pole_count())?
        }
    };
    let c = compare(&reference, &candidate, &poses)?;
    let md = to_markdown(&c);
    print!("{md}");
    if let Some(dir) = &a.out_dir {
        let csv = dir.join("compare.csv");
        ensure_parent(&csv)?;
        crate::write_output(Some(&csv), |w| write_points_csv(w, &c))?;
        std::fs::write(dir.join("compare.md"), &md)
            .map_err(|e| anyhow::anyhow!("{}: {e}", dir.join("compare.md").display()))?;
        plot_overlay(&dir.join("compare.svg"), &c, &reference, &candidate)?;
    }
    Ok(ExitCode::SUCCESS)
}
