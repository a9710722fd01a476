//! Criterion benches of the mesh level (`rmct_magnet::mesh`): one pose (α = 30°, θh = 22.5°,
//! twist 10°) of the FEM geometry on the coarse and the default (medium) mesh: fractions,
//! assembly, conjugate gradients and Maxwell stress.
use criterion::{criterion_group, criterion_main, Criterion};
use rmct_core::{AngleState, Design};
use rmct_magnet::{Geometry, MeshModel, MeshResolution};

const FEM_DESIGN: &str = include_str!("../geometry/fem_n4.toml");

fn mesh_pose(c: &mut Criterion) {
    let d = Design::from_toml_str(FEM_DESIGN).unwrap();
    let g = Geometry::from_design(d.magnetics.as_ref().unwrap()).unwrap();
    let s = AngleState::from_twist(10f64.to_radians(), 22.5f64.to_radians(), 30f64.to_radians());
    let mut group = c.benchmark_group("mesh");
    group.sample_size(10);
    for (name, res) in [
        ("mesh_pose_coarse", MeshResolution::coarse()),
        ("mesh_pose_medium", MeshResolution::medium()),
    ] {
        let m = MeshModel::new(g.clone(), res).unwrap();
        group.bench_function(name, |b| b.iter(|| m.evaluate(&s).unwrap()));
    }
    group.finish();
}

criterion_group!(benches, mesh_pose);
criterion_main!(benches);
