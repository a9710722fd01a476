//! `studies compare --fidelity`: the mesh level of the reluctance coupling beside the fast
//! network (docs/models.md, "Mesh reluctance network"), on the coarse mesh so that the default
//! suite stays fast; the mesh level's agreement with the FEM is asserted in
//! crates/magnet/tests/mesh.rs (RMCT_LONG=1).

use assert_cmd::Command;
use std::path::Path;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn path(p: &str) -> std::path::PathBuf {
    Path::new(ROOT).join(p)
}

#[test]
fn fidelity_both_prints_both_levels_and_their_distance() {
    let dir = tempfile::tempdir().unwrap();
    let out = Command::cargo_bin("studies")
        .unwrap()
        .args(["compare"])
        .arg(path("geometry/fem_n4.toml"))
        .arg(path("geometry/fem_n4.toml"))
        .args([
            "--coupling-a",
            "fem-fit",
            "--coupling-b",
            "reluctance",
            "--fidelity",
            "both",
            "--mesh",
            "coarse",
            "--alpha-deg",
            "0",
            "--step-deg",
            "15",
            "--out-dir",
        ])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // the mesh level takes seconds a pose: its progress is reported (plain lines off a
    // terminal, the last at the end)
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("progress: mesh level: 5/5 poses"), "{err}");
    let md = String::from_utf8(out.stdout).unwrap();
    assert!(md.contains("fast reluctance network (torque map)"), "{md}");
    assert!(md.contains("mesh reluctance network"), "{md}");
    assert!(md.contains("Distance between the levels"), "{md}");
    for f in [
        "compare_network.csv",
        "compare_network.md",
        "compare_network.svg",
        "compare_mesh.csv",
        "compare_mesh.md",
        "compare_levels.md",
    ] {
        assert!(dir.path().join(f).exists(), "{f}");
    }
    // the two levels' per-pose CSVs: the same poses (twist 0, 5, 15, 30, 45 at α = 0), the same
    // reference, and both levels give the propeller torque's sign and the equilibria
    let rows = |f: &str| -> Vec<Vec<f64>> {
        std::fs::read_to_string(dir.path().join(f))
            .unwrap()
            .lines()
            .skip(1)
            .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
            .collect()
    };
    let (net, mesh) = (rows("compare_network.csv"), rows("compare_mesh.csv"));
    assert_eq!(net.len(), 5);
    assert_eq!(mesh.len(), 5);
    let head = std::fs::read_to_string(dir.path().join("compare_mesh.csv")).unwrap();
    let cols: Vec<&str> = head.lines().next().unwrap().split(',').collect();
    let c = cols
        .iter()
        .position(|h| *h == "candidate_propeller_torque_nm")
        .unwrap_or_else(|| panic!("{cols:?}"));
    for (n, m) in net.iter().zip(&mesh) {
        assert_eq!(n[..3], m[..3]);
        let twist = n[2];
        if twist > 1.0 && twist < 44.0 {
            assert!(n[c] > 0.0 && m[c] > 0.0, "{n:?} {m:?}");
        } else {
            assert!(m[c].abs() < 1e-6, "{m:?}");
        }
    }
}

#[test]
fn fidelity_mesh_needs_a_reluctance_side() {
    let out = Command::cargo_bin("studies")
        .unwrap()
        .args(["compare"])
        .arg(path("geometry/fem_n4.toml"))
        .arg(path("geometry/fem_n4.toml"))
        .args(["--fidelity", "mesh"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains("--fidelity") && err.lines().count() == 1,
        "{err}"
    );
}

/// The prototype as shipped (Roschke steel) runs at the mesh level: the saturating steel is
/// solved, not refused (crates/magnet/tests/mesh_saturation.rs tests the physics).
#[test]
fn fidelity_mesh_runs_the_prototype_with_saturating_steel() {
    let dir = tempfile::tempdir().unwrap();
    let out = Command::cargo_bin("studies")
        .unwrap()
        .args(["compare"])
        .arg(path("geometry/chocron2014.toml"))
        .arg(path("geometry/chocron2014.toml"))
        .args([
            "--coupling-a",
            "reluctance",
            "--coupling-b",
            "reluctance",
            "--fidelity",
            "mesh",
            "--mesh",
            "coarse",
            "--alpha-deg",
            "0",
            "--step-deg",
            "45",
            "--out-dir",
        ])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let md = String::from_utf8(out.stdout).unwrap();
    assert!(md.contains("mesh level"), "{md}");
    let line = md
        .lines()
        .find(|l| l.starts_with("| secant stiffness 0-5 deg"))
        .unwrap_or_else(|| panic!("{md}"));
    let k: f64 = line.split('|').nth(3).unwrap().trim().parse().unwrap();
    // the coarse mesh, saturating steel: 0.76 N·m/rad (the medium mesh's is in docs/models.md)
    assert!(k > 0.5 && k < 1.2, "{line}");
}

/// The mesh level's poses are evaluated in parallel: the files are the same bytes with one
/// worker thread as with two.
#[test]
fn mesh_comparison_is_the_same_at_any_thread_count() {
    let run = |threads: &str| {
        let dir = tempfile::tempdir().unwrap();
        let out = Command::cargo_bin("studies")
            .unwrap()
            .env("RAYON_NUM_THREADS", threads)
            .args(["compare"])
            .arg(path("tests/data/fem/coupling3d_n4_linear.csv"))
            .arg(path("geometry/fem_n4.toml"))
            .args([
                "--coupling-b",
                "reluctance",
                "--fidelity",
                "mesh",
                "--mesh",
                "coarse",
            ])
            .args(["--alpha-deg", "0,30", "--out-dir"])
            .arg(dir.path())
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        ["compare.csv", "compare.md"].map(|f| std::fs::read(dir.path().join(f)).unwrap())
    };
    assert_eq!(run("1"), run("2"));
}
