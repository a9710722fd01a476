//! The mesh level's default solver (multigrid-preconditioned CG at `MULTIGRID_TOLERANCE`, its
//! cycle in single precision) gives the answer of the old one (MIC(0)-preconditioned CG at the
//! relative residual 10⁻⁹): every torque within 10⁻⁴ of the peak, on the coarse mesh of the FEM
//! geometry, at α = 0 and 30°; and in far fewer iterations.
use rmct_core::design::Design;
use rmct_core::AngleState;
use rmct_magnet::mesh::{MULTIGRID_TOLERANCE, PCG_TOLERANCE};
use rmct_magnet::{Geometry, MeshModel, MeshResolution, MeshSolver};

const FEM_DESIGN: &str = include_str!("../../../geometry/fem_n4.toml");

fn geometry() -> Geometry {
    let d = Design::from_toml_str(FEM_DESIGN).unwrap();
    Geometry::from_design(d.magnetics.as_ref().unwrap()).unwrap()
}

#[test]
fn multigrid_gives_the_mic_answer_within_1e_4_of_the_peak() {
    let mg = MeshModel::new(geometry(), MeshResolution::coarse()).unwrap();
    let mic = MeshModel::new(geometry(), MeshResolution::coarse())
        .unwrap()
        .with_solver(MeshSolver::Mic);
    assert_eq!(mg.solver(), MeshSolver::Multigrid);
    assert_eq!(mg.tolerance(), MULTIGRID_TOLERANCE);
    assert_eq!(mic.tolerance(), PCG_TOLERANCE);
    let mut poses = Vec::new();
    for (alpha_deg, theta_h_deg) in [(0.0, 0.0), (30.0, 22.5)] {
        for twist_deg in [5.0, 20.0, 35.0] {
            poses.push(AngleState::from_twist(
                f64::to_radians(twist_deg),
                f64::to_radians(theta_h_deg),
                f64::to_radians(alpha_deg),
            ));
        }
    }
    let old: Vec<_> = poses.iter().map(|s| mic.evaluate(s).unwrap()).collect();
    let new: Vec<_> = poses.iter().map(|s| mg.evaluate(s).unwrap()).collect();
    // the peak of these poses (twist 20° is near the curve's peak at α = 0)
    let peak = old
        .iter()
        .fold(0.0f64, |m, r| m.max(r.torques.propeller_nm.abs()));
    assert!(peak > 0.2, "{peak}");
    for ((s, a), b) in poses.iter().zip(&old).zip(&new) {
        let (t, u) = (a.torques, b.torques);
        for (x, y) in [
            (t.propeller_nm, u.propeller_nm),
            (t.motor_nm, u.motor_nm),
            (t.fork_nm, u.fork_nm),
        ] {
            assert!(
                (x - y).abs() < 1e-4 * peak,
                "{s:?}: MIC {t:?} vs multigrid {u:?}"
            );
        }
        assert!(
            (a.coenergy_j - b.coenergy_j).abs() < 1e-6 * a.coenergy_j.abs(),
            "{} vs {}",
            a.coenergy_j,
            b.coenergy_j
        );
        assert!(
            5 * b.iterations < a.iterations,
            "{s:?}: {} multigrid vs {} MIC iterations",
            b.iterations,
            a.iterations
        );
    }
}
