//! Seconds per pose of the mesh level, old against new in one run: `cargo run --release -p
//! rmct-magnet --example mesh_speed -- [coarse|medium|fine] [poses] [tolerance]`. The poses are a twist
//! sweep 0…45° at α = 30°, θh = 22.5° of the FEM geometry, single-threaded: MIC(0)-preconditioned
//! CG from ψ = 0 at every pose (the old solver), the multigrid-preconditioned CG from ψ = 0, and
//! the multigrid warm-started from the previous pose (the multigrid at the relative residual
//! `tolerance`, default `MULTIGRID_TOLERANCE`; MIC(0) at `PCG_TOLERANCE`). Prints the time of the material fractions
//! alone, the CPU seconds per pose, the CG iterations and the largest torque difference to the old
//! solver over the peak.
use rmct_core::{AngleState, Design};
use rmct_magnet::{Geometry, MeshModel, MeshResolution, MeshSolver};

/// CPU time of this thread [s] (/proc/thread-self/schedstat: the machine is shared, so wall
/// time measures the other jobs too).
fn cpu_s() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .map_or(f64::NAN, |ns| ns * 1e-9)
}

fn main() {
    let d = Design::from_toml_str(include_str!("../../../geometry/fem_n4.toml")).unwrap();
    let g = Geometry::from_design(d.magnetics.as_ref().unwrap()).unwrap();
    let mut args = std::env::args().skip(1);
    let res = match args.next().as_deref() {
        Some("coarse") => MeshResolution::coarse(),
        Some("fine") => MeshResolution::fine(),
        _ => MeshResolution::medium(),
    };
    let n: usize = args.next().and_then(|x| x.parse().ok()).unwrap_or(6);
    let tol: f64 = args
        .next()
        .and_then(|x| x.parse().ok())
        .unwrap_or(rmct_magnet::mesh::MULTIGRID_TOLERANCE);
    let poses: Vec<AngleState> = (0..n)
        .map(|k| {
            let tw = 45.0 * k as f64 / (n.max(2) - 1) as f64;
            AngleState::from_twist(tw.to_radians(), 22.5f64.to_radians(), 30f64.to_radians())
        })
        .collect();
    let m = MeshModel::new(g.clone(), res).unwrap();
    let t0 = cpu_s();
    for s in &poses {
        std::hint::black_box(m.fractions(s));
    }
    println!(
        "cells {}, fractions {:.3} s per pose",
        m.grid().cells(),
        (cpu_s() - t0) / n as f64
    );
    let mut reference: Vec<[f64; 2]> = Vec::new();
    for (name, solver, warm, tol) in [
        (
            "MIC(0), cold (old)",
            MeshSolver::Mic,
            false,
            rmct_magnet::mesh::PCG_TOLERANCE,
        ),
        ("multigrid, cold", MeshSolver::Multigrid, false, tol),
        ("multigrid, warm", MeshSolver::Multigrid, true, tol),
    ] {
        let m = MeshModel::new(g.clone(), res)
            .unwrap()
            .with_solver(solver)
            .with_tolerance(tol);
        let mut psi = Vec::new();
        let t0 = cpu_s();
        let mut out = Vec::new();
        let mut iters = Vec::new();
        for s in &poses {
            if !warm {
                psi.clear();
            }
            let r = m.evaluate_warm(s, &mut psi).unwrap();
            out.push([r.torques.propeller_nm, r.torques.fork_nm]);
            iters.push(r.iterations);
        }
        let dt = (cpu_s() - t0) / n as f64;
        if reference.is_empty() {
            reference = out.clone();
        }
        let peak = reference.iter().fold(0.0f64, |a, t| a.max(t[0].abs()));
        let diff = out.iter().zip(&reference).fold(0.0f64, |a, (x, y)| {
            a.max((x[0] - y[0]).abs()).max((x[1] - y[1]).abs())
        });
        println!(
            "{name}: {dt:.3} s per pose, iterations {iters:?}, max |ΔT|/peak {:.2e}",
            diff / peak
        );
    }
}
