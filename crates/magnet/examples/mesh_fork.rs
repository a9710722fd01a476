//! Exploration: which resolution drives the fork torque at α = 10°, 20° (twist 20°).
use rmct_core::design::Design;
use rmct_core::AngleState;
use rmct_magnet::{Geometry, MeshModel, MeshResolution};

fn main() {
    let d = Design::from_toml_str(include_str!("../../../geometry/fem_n4.toml")).unwrap();
    let g = Geometry::from_design(d.magnetics.as_ref().unwrap()).unwrap();
    let med = MeshResolution::medium();
    let variants = [
        ("medium", med),
        (
            "medium, polar 1.6°",
            MeshResolution {
                polar_step_rad: 1.6f64.to_radians(),
                ..med
            },
        ),
        (
            "medium, φ 180",
            MeshResolution {
                azimuth_cells: 180,
                ..med
            },
        ),
        (
            "medium, radial 0.8 mm, gap 4",
            MeshResolution {
                radial_step_m: 0.8e-3,
                gap_cells: 4,
                ..med
            },
        ),
        ("medium, samples 5", MeshResolution { samples: 5, ..med }),
    ];
    for (name, res) in variants {
        let m = MeshModel::new(g.clone(), res).unwrap();
        let f = |a: f64| {
            m.evaluate(&AngleState::from_twist(
                20f64.to_radians(),
                0.0,
                a.to_radians(),
            ))
            .unwrap()
            .torques
        };
        let (t10, t20) = (f(10.0), f(20.0));
        println!(
            "{name}: fork α10 {:.5} ({:+.0} %) α20 {:.5} ({:+.0} %), prop α10 {:.4}",
            t10.fork_nm,
            100.0 * (t10.fork_nm / -0.009769 - 1.0),
            t20.fork_nm,
            100.0 * (t20.fork_nm / -0.042103 - 1.0),
            t10.propeller_nm
        );
    }
}
