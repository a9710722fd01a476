//! `studies compare A B`: two coupling laws, or a law against a torque table (CSV).

use crate::{ensure_parent, parse_list};
use anyhow::Context;
use rmct_study::commands::compare::{
    compare, compare_observed, is_table_file as is_table, plot_overlay, poses_of, to_markdown,
    write_points_csv, Grid, Pose, Side,
};
use rmct_study::model::models::CouplingKind;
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
    /// With `--fidelity both`: compare_network.*, compare_mesh.* and compare_levels.md (the
    /// mesh level against the fast network); the mesh level gets no SVG (its curves would cost
    /// one mesh solve per 0.5° of twist).
    #[arg(long)]
    out_dir: Option<PathBuf>,
    /// Fidelity of a `reluctance` side: `network` (the fast reluctance network, its torque map,
    /// as every other command uses), `mesh` (the mesh reluctance network, seconds per pose) or
    /// `both` (both comparisons, and how far the two levels are apart).
    #[arg(long, default_value = "network")]
    fidelity: Fidelity,
    /// Resolution of the mesh level: coarse (about 0.1 s per pose at N = 4), medium (the
    /// default, about 0.3 s), fine (about 1 s) or extrapolated (the first-order bias removed
    /// from two finer meshes, about 5 s), more at high N; docs/models.md, "Mesh reluctance
    /// network", "Richardson extrapolation".
    #[arg(long, default_value = "medium")]
    mesh: MeshLevel,
}

/// Resolution of the mesh level in `studies compare`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum MeshLevel {
    /// Coarse mesh (physics tests).
    Coarse,
    /// Medium mesh (the default level).
    Medium,
    /// Fine mesh (convergence study).
    Fine,
    /// The Richardson extrapolation of the medium mesh refined by 3/2 and by 9/4 (the
    /// first-order bias removed; about 24× a medium pose's time).
    Extrapolated,
}

impl MeshLevel {
    fn spec(self) -> rmct_study::model::fidelity::MeshLevel {
        use rmct_study::model::fidelity::MeshLevel as L;
        match self {
            MeshLevel::Coarse => L::Coarse,
            MeshLevel::Medium => L::Medium,
            MeshLevel::Fine => L::Fine,
            MeshLevel::Extrapolated => L::Extrapolated,
        }
    }
}

/// Fidelity of the reluctance coupling in `studies compare`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Fidelity {
    /// The fast reluctance network (torque map).
    Network,
    /// The mesh reluctance network.
    Mesh,
    /// Both levels.
    Both,
}

fn side(path: &Path, kind: CouplingKind, mesh: Option<MeshLevel>) -> anyhow::Result<Side> {
    let level = mesh.map(|l| (l.spec().spec(), format!("{l:?}")));
    Ok(Side::from_file(
        path,
        kind,
        level.as_ref().map(|(r, n)| (*r, n.as_str())),
    )?)
}

pub fn execute(a: &CompareArgs) -> anyhow::Result<ExitCode> {
    let reluctance = |p: &Path, k: CouplingKind| !is_table(p) && k == CouplingKind::Reluctance;
    if a.fidelity != Fidelity::Network
        && !reluctance(&a.a, a.coupling_a)
        && !reluctance(&a.b, a.coupling_b)
    {
        return Err(rmct_study::Error::argument(
            "--fidelity",
            "mesh and both apply to a design compared with --coupling-a/--coupling-b reluctance; neither side is one",
        )
        .into());
    }
    let levels: &[(bool, &str)] = match a.fidelity {
        Fidelity::Network => &[(false, "")],
        Fidelity::Mesh => &[(true, "")],
        Fidelity::Both => &[(false, "_network"), (true, "_mesh")],
    };
    refuse_clashes(a, levels)?;
    // every side of every level is built, and its poses checked, before anything is computed:
    // a level that cannot be built fails the command before the other prints its comparison
    let mut prepared = Vec::new();
    for &(mesh, suffix) in levels {
        let level = mesh.then_some(a.mesh);
        let reference = side(&a.a, a.coupling_a, level)?;
        let candidate = side(&a.b, a.coupling_b, level)?;
        let poses = poses(a, &reference, &candidate)?;
        prepared.push((reference, candidate, poses, mesh, suffix));
    }
    let mut laws = Vec::new();
    for (reference, candidate, poses, mesh, suffix) in &prepared {
        if let Some(c) = run(a, reference, candidate, poses, *mesh, suffix)? {
            laws.push(c);
        }
    }
    if let [network, mesh] = &laws[..] {
        // the distance between the levels: the mesh level as reference
        let c = compare(mesh, network, &poses(a, mesh, network)?)?;
        let md = format!(
            "\n# Distance between the levels (reference: mesh level, candidate: fast network)\n\n{}",
            to_markdown(&c)
        );
        print!("{md}");
        if let Some(dir) = &a.out_dir {
            let p = dir.join("compare_levels.md");
            ensure_parent(&p)?;
            std::fs::write(&p, &md).with_context(|| p.display().to_string())?;
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// The reluctance side of a level (for the distance between the levels), if any.
fn reluctance_side(a: &CompareArgs, reference: &Side, candidate: &Side) -> Option<Side> {
    let pick = |p: &Path, k: CouplingKind| !is_table(p) && k == CouplingKind::Reluctance;
    if pick(&a.a, a.coupling_a) {
        Some(reference.clone())
    } else if pick(&a.b, a.coupling_b) {
        Some(candidate.clone())
    } else {
        None
    }
}

/// The poses of a level: a table side's (of the command's files, or of the level), else the
/// grid of `--alpha-deg`, `--theta-h-deg` and `--step-deg`.
fn poses(a: &CompareArgs, reference: &Side, candidate: &Side) -> anyhow::Result<Vec<Pose>> {
    let table = table_side(a)?;
    let mut sides: Vec<&Side> = table.iter().collect();
    sides.extend([reference, candidate]);
    let grid = || -> Result<Grid, rmct_study::Error> {
        let list = |flag: &str, text: &str| {
            parse_list(flag, text).map_err(|e| {
                let msg = e.to_string();
                let msg = msg
                    .strip_prefix(&format!("{flag}: "))
                    .unwrap_or(&msg)
                    .to_string();
                rmct_study::Error::argument(flag, msg)
            })
        };
        Ok(Grid {
            alpha_deg: list("--alpha-deg", &a.alpha_deg)?,
            theta_h_deg: list("--theta-h-deg", &a.theta_h_deg)?,
            step_deg: a.step_deg,
        })
    };
    Ok(poses_of(&sides, &grid, "--alpha-deg")?)
}

/// The table side of the command, if either file is a table.
fn table_side(a: &CompareArgs) -> anyhow::Result<Option<Side>> {
    for p in [&a.a, &a.b] {
        if is_table(p) {
            return Ok(Some(Side::table(p)?));
        }
    }
    Ok(None)
}

/// One level's comparison: prints it, writes its files; returns its reluctance side.
fn run(
    a: &CompareArgs,
    reference: &Side,
    candidate: &Side,
    poses: &[Pose],
    mesh: bool,
    suffix: &str,
) -> anyhow::Result<Option<Side>> {
    let c = if mesh {
        // seconds a pose: a progress bar on a terminal
        let mut progress = crate::progress::PoseProgress::new(poses.len(), "mesh level");
        let c = compare_observed(reference, candidate, poses, &mut |done, total| {
            progress.update(done, total)
        });
        progress.finish();
        c?
    } else {
        compare(reference, candidate, poses)?
    };
    let level = if mesh {
        "mesh reluctance network (rmct_magnet::mesh)"
    } else {
        "fast reluctance network (torque map)"
    };
    let rel = reluctance_side(a, reference, candidate);
    let md = if rel.is_some() {
        format!(
            "Fidelity of the reluctance coupling: {level}\n\n{}",
            to_markdown(&c)
        )
    } else {
        to_markdown(&c)
    };
    print!("{md}");
    if let Some(dir) = &a.out_dir {
        let csv = dir.join(format!("compare{suffix}.csv"));
        ensure_parent(&csv)?;
        crate::write_output(Some(&csv), |w| write_points_csv(w, &c))?;
        let mdp = dir.join(format!("compare{suffix}.md"));
        std::fs::write(&mdp, &md).with_context(|| mdp.display().to_string())?;
        if !mesh {
            plot_overlay(
                &dir.join(format!("compare{suffix}.svg")),
                &c,
                reference,
                candidate,
            )?;
        }
    }
    Ok(rel)
}

/// Refuses an `--out-dir` whose files (for the levels run) would overwrite an input.
fn refuse_clashes(a: &CompareArgs, levels: &[(bool, &str)]) -> anyhow::Result<()> {
    let Some(dir) = &a.out_dir else {
        return Ok(());
    };
    let mut files: Vec<PathBuf> = Vec::new();
    for &(mesh, suffix) in levels {
        files.push(dir.join(format!("compare{suffix}.csv")));
        files.push(dir.join(format!("compare{suffix}.md")));
        if !mesh {
            files.push(dir.join(format!("compare{suffix}.svg")));
        }
    }
    if levels.len() == 2 {
        files.push(dir.join("compare_levels.md"));
    }
    let inputs = [
        crate::paths::Named::new("A", &a.a),
        crate::paths::Named::new("B", &a.b),
    ];
    let outputs: Vec<crate::paths::Named> = files
        .iter()
        .map(|f| crate::paths::Named::new("--out-dir", f))
        .collect();
    crate::paths::refuse_clashes(&inputs, &outputs)
}
