//! The mesh level in studies (coarse mesh, linear steel, a few points so that the default suite
//! stays fast): `[models] fidelity = "mesh"` against the shared 3-D FEM table, `[verify]`'s
//! outputs and ranks, the same bytes at `--jobs 1` and 2, `--resume` without recomputation, and
//! `studies audit` on a small sample.
use std::path::{Path, PathBuf};

mod common;
use common::{read, repo, studies};

/// Writes `dir/NAME.toml` over the FEM geometry (linear steel): `name`, `base_design`, `body`.
fn fem_study(dir: &Path, name: &str, body: &str) -> PathBuf {
    let p = dir.join(format!("{name}.toml"));
    let design = repo().join("geometry/fem_n4.toml");
    std::fs::write(
        &p,
        format!(
            "name = \"{name}\"\nbase_design = \"{}\"\n{body}",
            design.display()
        ),
    )
    .unwrap();
    p
}

fn cell(csv: &str, row: usize, col: &str) -> String {
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let c = head
        .iter()
        .position(|h| *h == col)
        .unwrap_or_else(|| panic!("{col}: {head:?}"));
    lines
        .nth(row)
        .unwrap()
        .split(',')
        .nth(c)
        .unwrap()
        .to_string()
}

#[test]
fn fidelity_mesh_rows_are_the_mesh_levels_and_near_the_fem() {
    let tmp = tempfile::tempdir().unwrap();
    let body = |fidelity: &str| {
        format!("[models]\ncoupling = \"reluctance\"\nfidelity = \"{fidelity}\"\nmesh = \"coarse\"\n[sweep]\n\"magnetics.air_gap_mm\" = [1.5]\n[metrics]\ncompute = [\"stiffness_nm_per_rad\", \"slip_torque_nm\", \"pullout_twist_deg\", \"magnet_min_b_t\"]\nalpha_deg = [0]\n")
    };
    let mesh = fem_study(tmp.path(), "mesh_rows", &body("mesh"));
    let net = fem_study(tmp.path(), "net_rows", &body("network"));
    for (s, out) in [(&mesh, "m"), (&net, "n")] {
        studies()
            .args(["run", "-q", "--out"])
            .arg(tmp.path().join(out))
            .arg(s)
            .assert()
            .success();
    }
    let m = read(&tmp.path().join("m/results.csv"));
    let n = read(&tmp.path().join("n/results.csv"));
    let num = |csv: &str, c: &str| cell(csv, 0, c).parse::<f64>().unwrap();
    // the shared FEM table at α = 0: peak 0.2416 N·m at 18.6° (parabola through its samples);
    // the coarse mesh is +7 % there (docs/models.md, mesh convergence)
    let slip = num(&m, "slip_torque_nm");
    assert!((slip - 0.2416).abs() < 0.12 * 0.2416, "{m}");
    assert!((num(&m, "pullout_twist_deg") - 18.6).abs() < 4.0, "{m}");
    // the mesh level's stiffness at N = 4 is the secant 0–5°, which the FEM table measures:
    // 0.536 N·m/rad (the coarse mesh +5 %; the network is −20 % there, docs/models.md)
    let k = num(&m, "stiffness_nm_per_rad");
    assert!((k - 0.536).abs() < 0.10 * 0.536, "{m}");
    assert_ne!(cell(&m, 0, "slip_torque_nm"), cell(&n, 0, "slip_torque_nm"));
    // magnet health stays at the network level
    assert_eq!(cell(&m, 0, "magnet_min_b_t"), cell(&n, 0, "magnet_min_b_t"));
    let sj = read(&tmp.path().join("m/study.json"));
    assert!(sj.contains("\"fidelity\": \"mesh\""), "{sj}");
    // a study without the keys keeps its study.json bytes: no fidelity key written
    assert!(!read(&tmp.path().join("n/study.json")).contains("fidelity"));
}

fn verify_study(dir: &Path) -> PathBuf {
    fem_study(
        dir,
        "verify_rows",
        "[models]\ncoupling = \"reluctance\"\nmesh = \"coarse\"\n[sweep]\n\"magnetics.air_gap_mm\" = [1.0, 1.5, 2.5]\n[metrics]\ncompute = [\"stiffness_nm_per_rad\", \"slip_torque_nm\", \"pullout_twist_deg\"]\nalpha_deg = [0]\n[verify]\ntop = 2\nmetrics = [\"slip_torque_nm\"]\n",
    )
}

#[test]
fn verify_writes_ranks_the_same_bytes_at_any_jobs_and_resumes_without_recomputing() {
    let tmp = tempfile::tempdir().unwrap();
    let study = verify_study(tmp.path());
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    for (dir, jobs) in [(&a, "1"), (&b, "2")] {
        studies()
            .args(["run", "-q", "--jobs", jobs, "--oversubscribe", "--out"])
            .arg(dir)
            .arg(&study)
            .assert()
            .success();
    }
    for f in [
        "results.csv",
        "verify.csv",
        "verify.jsonl",
        "summary.md",
        "study.json",
    ] {
        assert_eq!(read(&a.join(f)), read(&b.join(f)), "{f}");
    }
    // the verify step reports its progress (plain lines off a terminal): before its first
    // point and at its end, the two points of `top = 2`
    let c = tmp.path().join("c");
    let out = studies()
        .args(["run", "--jobs", "1", "--out"])
        .arg(&c)
        .arg(&study)
        .output()
        .unwrap();
    assert!(out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("progress: verify: 0/2 points at the mesh level")
            && err.contains("progress: verify: 2/2 points at the mesh level"),
        "{err}"
    );
    assert_eq!(read(&a.join("verify.csv")), read(&c.join("verify.csv")));
    let v = read(&a.join("verify.csv"));
    assert!(
        v.starts_with("point,magnetics.air_gap_mm,operating.alpha_deg,metric,network,mesh,difference,difference_pct,rank_network,rank_mesh,error\n"),
        "{v}"
    );
    // the two strongest by the network: the thinnest gaps, in order; both levels agree that a
    // thinner gap is stronger (the same ranks), and the mesh values are the mesh level's
    assert_eq!(v.lines().count(), 3, "{v}");
    assert_eq!(cell(&v, 0, "point"), "0");
    assert_eq!(cell(&v, 1, "point"), "1");
    for r in 0..2 {
        assert_eq!(cell(&v, r, "rank_network"), (r + 1).to_string());
        assert_eq!(cell(&v, r, "rank_mesh"), (r + 1).to_string());
        let (n, m, d) = (
            cell(&v, r, "network").parse::<f64>().unwrap(),
            cell(&v, r, "mesh").parse::<f64>().unwrap(),
            cell(&v, r, "difference").parse::<f64>().unwrap(),
        );
        assert!((d - (m - n)).abs() < 1e-12, "{v}");
        let results = read(&a.join("results.csv"));
        assert_eq!(
            cell(&results, r, "slip_torque_nm").parse::<f64>().unwrap(),
            n
        );
    }
    let md = read(&a.join("summary.md"));
    assert!(md.contains("## Verified at the mesh level"), "{md}");
    assert!(
        md.contains("### `slip_torque_nm`: top 2, 0 change rank"),
        "{md}"
    );
    // --resume of a complete run: the verify is not recomputed (a value planted in
    // verify.jsonl comes back in verify.csv), and it then names the rank change
    let jl = read(&a.join("verify.jsonl"));
    let first = jl.lines().next().unwrap().to_string();
    let planted = {
        let mut x: serde_json::Value = serde_json::from_str(&first).unwrap();
        x["metrics"]["slip_torque_nm"] = serde_json::json!("0.001");
        x.to_string()
    };
    std::fs::write(a.join("verify.jsonl"), jl.replacen(&first, &planted, 1)).unwrap();
    studies()
        .args(["run", "-q", "--resume", "--out"])
        .arg(&a)
        .arg(&study)
        .assert()
        .success();
    let v2 = read(&a.join("verify.csv"));
    assert_eq!(cell(&v2, 0, "mesh"), "0.001", "{v2}");
    assert_eq!(cell(&v2, 0, "rank_mesh"), "2", "{v2}");
    let md = read(&a.join("summary.md"));
    assert!(md.contains("top 2, 2 change rank"), "{md}");
    // an interrupted verify (one point missing from verify.jsonl, no verify.csv) is completed by
    // --resume with only that point, to the bytes of the complete run
    let jl = read(&b.join("verify.jsonl"));
    std::fs::write(
        b.join("verify.jsonl"),
        jl.lines().next().unwrap().to_string() + "\n",
    )
    .unwrap();
    std::fs::remove_file(b.join("verify.csv")).unwrap();
    studies()
        .args(["run", "-q", "--resume", "--out"])
        .arg(&b)
        .arg(&study)
        .assert()
        .success();
    assert_eq!(read(&b.join("verify.jsonl")), jl);
    assert_eq!(read(&b.join("verify.csv")), v);
}

#[test]
fn mesh_level_keys_are_checked_at_load() {
    let tmp = tempfile::tempdir().unwrap();
    for (body, key) in [
        ("[models]\nfidelity = \"mesh\"\n[sweep]\n\"fem_fit.amplitude_nm\" = [0.1]\n", "models.fidelity"),
        ("[models]\ncoupling = \"reluctance\"\nfidelity = \"mesh\"\n[sweep]\n\"magnetics.air_gap_mm\" = [1.5]\n[verify]\ntop = 2\n", "verify"),
        ("[models]\ncoupling = \"reluctance\"\n[sweep]\n\"magnetics.air_gap_mm\" = [1.5]\n[verify]\ntop = 0\n", "verify.top"),
        ("[models]\ncoupling = \"reluctance\"\n[sweep]\n\"magnetics.air_gap_mm\" = [1.5]\n[verify]\ntop = 2\nmetrics = [\"pullout_twist_deg\"]\n", "verify.metrics"),
        ("[models]\ncoupling = \"reluctance\"\nmesh = \"huge\"\n[sweep]\n\"magnetics.air_gap_mm\" = [1.5]\n", "models.mesh"),
        ("[models]\ncoupling = \"reluctance\"\n[sweep]\n\"magnetics.air_gap_mm\" = [1.5]\n[verify]\ntpo = 2\n", "tpo"),
    ] {
        let s = fem_study(tmp.path(), "bad", body);
        let out = studies().args(["check"]).arg(&s).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{body}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(&format!("`{key}`")), "{body}: {err}");
    }
}

#[test]
fn audit_of_a_small_sample_compares_both_levels_at_any_jobs() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    for (dir, jobs) in [(&a, "1"), (&b, "2")] {
        studies()
            .args([
                "audit",
                "studies/fidelity_audit.toml",
                "--samples",
                "2",
                "--seed",
                "7",
            ])
            .args(["--mesh", "coarse", "--jobs", jobs, "--out"])
            .arg(dir)
            .assert()
            .success();
    }
    for f in ["audit.csv", "audit.md", "audit.jsonl"] {
        assert_eq!(read(&a.join(f)), read(&b.join(f)), "{f}");
    }
    let csv = read(&a.join("audit.csv"));
    assert_eq!(csv.lines().count(), 3, "{csv}");
    for r in 0..2 {
        assert_eq!(cell(&csv, r, "error"), "", "{csv}");
        for q in [
            "stiffness_a0_nm_per_rad",
            "slip_torque_nm",
            "fork_torque_a30_nm",
        ] {
            let n: f64 = cell(&csv, r, &format!("{q}__network")).parse().unwrap();
            let m: f64 = cell(&csv, r, &format!("{q}__mesh")).parse().unwrap();
            // the same quantity from two models of one coupling: the same sign (the sizes
            // differ by the network's error, which the audit measures: at N = 12 its stiffness
            // at alignment is a quarter of the mesh level's)
            assert!(n * m > 0.0 && n.is_finite() && m.is_finite(), "{q}: {csv}");
        }
    }
    for r in 0..2 {
        for level in ["network", "mesh"] {
            let v: f64 = cell(&csv, r, &format!("reversal_a0_pct__{level}"))
                .parse()
                .unwrap();
            assert!((0.0..=100.0).contains(&v), "{level}: {csv}");
        }
    }
    let md = read(&a.join("audit.md"));
    assert!(md.contains("| `slip_torque_nm` | % |"), "{md}");
    assert!(md.contains("Largest reversal at those twists"), "{md}");
    // --resume of a complete audit evaluates nothing and keeps the bytes
    let out = studies()
        .args([
            "audit",
            "studies/fidelity_audit.toml",
            "--samples",
            "2",
            "--seed",
            "7",
        ])
        .args(["--mesh", "coarse", "--resume", "--out"])
        .arg(&a)
        .output()
        .unwrap();
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("0 evaluated now"));
    assert_eq!(read(&a.join("audit.csv")), read(&b.join("audit.csv")));
}

/// The FEM geometry at N = 8 with its 8 mm magnets: the pole face spans
/// 45° − 2·asin(8/43) = 23.56° at the pole-face radius 21.5 mm.
const N8: &str =
    "\"magnetics.pole_count\" = [8, 8]\n\"magnetics.magnet_thickness_mm\" = [8.0, 8.0]\n";

#[test]
fn a_design_with_limbs_wider_than_the_pole_face_is_evaluated_at_the_mesh_level_with_a_note() {
    let tmp = tempfile::tempdir().unwrap();
    // limbs just inside (23.4°) and just outside (23.8°) the pole face: the first at
    // fidelity = "mesh" by the study's choice, the second at the mesh level because the fast
    // network cannot represent it
    let body = |fidelity: &str, limbs: &str| {
        format!("[models]\ncoupling = \"reluctance\"\nfidelity = \"{fidelity}\"\nmesh = \"coarse\"\n[sweep]\nmode = \"zip\"\n{N8}\"magnetics.limb_span_deg\" = [{limbs}]\n[metrics]\ncompute = [\"stiffness_nm_per_rad\", \"slip_torque_nm\", \"pullout_twist_deg\", \"magnet_min_b_t\"]\nalpha_deg = [0]\n")
    };
    let net = fem_study(tmp.path(), "wide_net", &body("network", "23.4, 23.8"));
    let mesh = fem_study(tmp.path(), "wide_mesh", &body("mesh", "23.4, 27.5"));
    for (s, out) in [(&net, "n"), (&mesh, "m")] {
        studies()
            .args(["run", "-q", "--out"])
            .arg(tmp.path().join(out))
            .arg(s)
            .assert()
            .success();
    }
    let n = read(&tmp.path().join("n/results.csv"));
    let m = read(&tmp.path().join("m/results.csv"));
    let num = |csv: &str, r: usize, c: &str| cell(csv, r, c).parse::<f64>().unwrap();
    // no error row: both designs get their metrics
    for r in 0..2 {
        assert_eq!(cell(&n, r, "error"), "", "{n}");
        assert!(num(&n, r, "slip_torque_nm") > 0.0, "{n}");
        assert!(num(&n, r, "stiffness_nm_per_rad") > 0.0, "{n}");
    }
    // the geometry changes by 0.4° of limb: the mesh-level torque changes by little, so the
    // automatic switch is to the same level as fidelity = "mesh" (continuous across the limit)
    let (inside, outside) = (num(&m, 0, "slip_torque_nm"), num(&n, 1, "slip_torque_nm"));
    assert!((outside - inside).abs() < 0.03 * inside, "{m}\n{n}");
    // the mesh level gives no flux density per part: that metric is empty, the row says why
    assert_eq!(cell(&n, 1, "magnet_min_b_t"), "", "{n}");
    let jl = read(&tmp.path().join("n/results.jsonl"));
    let rows: Vec<serde_json::Value> = jl
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert!(rows[0].get("note").is_none(), "{jl}");
    let note = rows[1]["note"].as_str().unwrap();
    assert!(
        note.contains("mesh level") && note.contains("pole-face span"),
        "{note}"
    );
    // the wide limbs of the prototype's fraction of the pitch (27.5° at N = 8): a valid design
    // whose mesh-level coupling is stiff and strong
    assert!(num(&m, 1, "slip_torque_nm") > 0.5 * inside, "{m}");
    assert!(num(&m, 1, "stiffness_nm_per_rad") > 0.0, "{m}");
}

#[test]
fn torque_of_a_design_with_limbs_wider_than_the_pole_face_gives_mesh_level_curves() {
    let out = studies()
        .args(["torque", "geometry/fem_n4.toml", "--coupling", "reluctance"])
        .args([
            "--set",
            "magnetics.pole_count=8",
            "--set",
            "magnetics.limb_span_deg=27.5",
        ])
        .args(["--step-deg", "11.25"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(err.contains("mesh level"), "{err}");
    let csv = String::from_utf8(out.stdout).unwrap();
    let t: Vec<f64> = (0..5)
        .map(|r| cell(&csv, r, "propeller_torque_nm").parse().unwrap())
        .collect();
    // twists −22.5, −11.25, 0, 11.25, 22.5°: restoring (odd in the twist by the mirror symmetry,
    // zero at alignment and at half a period)
    assert!(t[3] > 0.05 && t[1] < -0.05, "{csv}");
    assert!((t[3] + t[1]).abs() < 1e-3 * t[3], "{csv}");
    assert!(
        t[2].abs() < 1e-3 * t[3] && t[0].abs() < 1e-3 * t[3],
        "{csv}"
    );
}

#[test]
fn a_sharded_verify_run_merged_then_resumed_gives_the_unsharded_bytes() {
    let tmp = tempfile::tempdir().unwrap();
    let study = verify_study(tmp.path());
    let whole = tmp.path().join("whole");
    studies()
        .args(["run", "-q", "--out"])
        .arg(&whole)
        .arg(&study)
        .assert()
        .success();
    let sharded = tmp.path().join("s");
    for s in ["1/2", "2/2"] {
        studies()
            .args(["run", "-q", "--shard", s, "--out"])
            .arg(&sharded)
            .arg(&study)
            .assert()
            .success();
    }
    let merged = tmp.path().join("merged");
    studies()
        .args(["merge", "-q"])
        .arg(&sharded)
        .arg("--out")
        .arg(&merged)
        .assert()
        .success();
    // the merge writes the rows; the verify step runs on the merged directory
    assert!(!merged.join("verify.csv").exists());
    studies()
        .args(["run", "-q", "--resume", "--out"])
        .arg(&merged)
        .arg(&study)
        .assert()
        .success();
    for f in ["results.csv", "verify.csv", "verify.jsonl", "summary.md"] {
        assert_eq!(read(&whole.join(f)), read(&merged.join(f)), "{f}");
    }
}

/// A small search on the FEM geometry (linear steel): the most slip torque at α = 0 for the
/// least magnet, over the gap and the magnet thickness, its front re-evaluated at the coarse
/// mesh level.
const FRONT_SEARCH: &str = "[models]\ncoupling = \"reluctance\"\nmesh = \"coarse\"\n\
[optimize]\npopulation = 4\ngenerations = 1\nseed = 3\nverify_front = true\n\
[[optimize.variables]]\nkey = \"magnetics.air_gap_mm\"\nmin = 1.0\nmax = 2.5\n\
[[optimize.variables]]\nkey = \"magnetics.magnet_thickness_mm\"\nmin = 4.0\nmax = 10.0\n\
[[optimize.objectives]]\nmetric = \"slip_torque_nm\"\ngoal = \"max\"\nalpha_deg = 0\n\
[[optimize.objectives]]\nmetric = \"magnet_mass_kg\"\ngoal = \"min\"\nalpha_deg = 0\n";

#[test]
fn the_front_is_re_evaluated_at_the_mesh_level_the_same_bytes_at_any_jobs() {
    let tmp = tempfile::tempdir().unwrap();
    let file = fem_study(tmp.path(), "front_search", FRONT_SEARCH);
    let run = |out: &str, jobs: &str| {
        let o = studies()
            .arg("optimize")
            .arg(&file)
            .args(["-q", "--jobs", jobs, "--oversubscribe", "--out"])
            .arg(tmp.path().join(out))
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        read(&tmp.path().join(out).join("front_mesh.csv"))
    };
    let one = run("a", "1");
    assert_eq!(one, run("b", "2"), "front_mesh.csv depends on --jobs");
    let front = read(&tmp.path().join("a/front.csv"));
    let (fh, mh) = (front.lines().next().unwrap(), one.lines().next().unwrap());
    // front.csv's columns, then the mesh level's verdict
    assert_eq!(format!("{fh},feasible,on_front,error"), mh);
    let ids = |t: &str| -> Vec<String> {
        t.lines()
            .skip(1)
            .map(|l| l.split(',').next().unwrap().to_string())
            .collect()
    };
    assert_eq!(
        ids(&front),
        ids(&one),
        "the same designs, in the same order"
    );
    assert!(!ids(&one).is_empty());
    let col = "slip_torque_nm@0deg";
    for r in 0..ids(&one).len() {
        let net: f64 = cell(&front, r, col).parse().unwrap();
        let mesh: f64 = cell(&one, r, col).parse().unwrap();
        // the levels differ (the network is low near alignment, the coarse mesh high on the
        // peak) but by less than the documented spread: within −10 … +40 % of the network
        assert!(
            mesh != net && mesh > 0.9 * net && mesh < 1.4 * net,
            "{r}: {net} {mesh}"
        );
        // the mass is the same model at both levels
        assert_eq!(
            cell(&front, r, "magnet_mass_kg@0deg"),
            cell(&one, r, "magnet_mass_kg@0deg")
        );
    }
    let md = read(&tmp.path().join("a/summary.md"));
    assert!(md.contains("## The front at the mesh level"), "{md}");
}

#[test]
fn a_front_verify_needs_the_reluctance_network() {
    let tmp = tempfile::tempdir().unwrap();
    let body = FRONT_SEARCH.replace("coupling = \"reluctance\"", "coupling = \"fem-fit\"");
    let file = fem_study(tmp.path(), "front_fem_fit", &body);
    let o = studies().arg("check").arg(&file).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(
        err.contains("front_fem_fit.toml:") && err.contains("optimize.verify_front"),
        "{err}"
    );
}
