//! Criterion benches of the mesh level (`rmct_magnet::mesh`): one pose (α = 30°, θh = 22.5°,
//! twist 10°) of the FEM geometry on the coarse and the default (medium) mesh, all of
//! fractions, assembly, conjugate gradients and Maxwell stress, with the multigrid
//! preconditioner (the default) and with MIC(0) (the slower solver), in one run; and one pose
//! (α = 0, twist 5°) of the prototype with its saturating Roschke steel on the coarse mesh
//! (`mesh_pose_coarse_roschke`: about 25 linear solves); and the first pose on the extrapolated
//! level (`mesh_pose_extrapolated`: the medium mesh refined by 3/2 and by 9/4, multigrid).
use criterion::{criterion_group, criterion_main, Criterion};
use rmct_core::{AngleState, Design};
use rmct_magnet::{Geometry, MeshLevelModel, MeshLevelSpec, MeshModel, MeshResolution, MeshSolver};

const FEM_DESIGN: &str = include_str!("../geometry/fem_n4.toml");
const PROTOTYPE: &str = include_str!("../geometry/chocron2014.toml");

fn mesh_pose(c: &mut Criterion) {
    let d = Design::from_toml_str(FEM_DESIGN).unwrap();
    let g = Geometry::from_design(d.magnetics.as_ref().unwrap()).unwrap();
    let s = AngleState::from_twist(10f64.to_radians(), 22.5f64.to_radians(), 30f64.to_radians());
    let mut group = c.benchmark_group("mesh");
    group.sample_size(10);
    for (name, res) in [
        ("coarse", MeshResolution::coarse()),
        ("medium", MeshResolution::medium()),
    ] {
        for (solver, tag) in [
            (MeshSolver::Multigrid, "multigrid"),
            (MeshSolver::Mic, "mic"),
        ] {
            let m = MeshModel::new(g.clone(), res).unwrap().with_solver(solver);
            group.bench_function(format!("mesh_pose_{name}_{tag}"), |b| {
                b.iter(|| m.evaluate(&s).unwrap())
            });
        }
    }
    let x = MeshLevelModel::new(g.clone(), MeshLevelSpec::extrapolated()).unwrap();
    group.bench_function("mesh_pose_extrapolated", |b| {
        b.iter(|| x.evaluate(&s).unwrap())
    });
    let d = Design::from_toml_str(PROTOTYPE).unwrap();
    let g = Geometry::from_design(d.magnetics.as_ref().unwrap()).unwrap();
    assert!(!g.steel.is_linear());
    let s = AngleState::from_twist(5f64.to_radians(), 0.0, 0.0);
    let m = MeshModel::new(g, MeshResolution::coarse()).unwrap();
    group.bench_function("mesh_pose_coarse_roschke", |b| {
        b.iter(|| m.evaluate(&s).unwrap())
    });
    group.finish();
}

criterion_group!(benches, mesh_pose);
criterion_main!(benches);
