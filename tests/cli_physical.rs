//! A static result that fails the physical check of a coupling is an error row with its reason,
//! never a ranked result: small air gaps (0.1–0.3 mm) with saturating steel give the reluctance
//! network an anti-restoring torque (−0.70 N·m at +17.5° twist at 0.2 mm, its pull-out at a
//! negative twist), which `summary.md` ranked best. The same study at the prototype's 1.5 mm gap
//! passes the check.

use assert_cmd::Command;

const DESIGN: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/geometry/chocron2014.toml");

fn run(dir: &std::path::Path, gaps: &str) -> (String, String) {
    std::fs::copy(DESIGN, dir.join("chocron2014.toml")).unwrap();
    let study = dir.join("gap.toml");
    std::fs::write(
        &study,
        format!(
            "name = \"gap\"\nbase_design = \"chocron2014.toml\"\n[models]\ncoupling = \"reluctance\"\n\
             [sweep]\n\"magnetics.air_gap_mm\" = [{gaps}]\n[metrics]\nalpha_deg = [0]\n"
        ),
    )
    .unwrap();
    let out = dir.join("out");
    let r = Command::cargo_bin("studies")
        .unwrap()
        .arg("run")
        .arg(&study)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    // failed points: exit 1, every row written
    assert_eq!(
        r.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&r.stderr)
    );
    (
        std::fs::read_to_string(out.join("results.csv")).unwrap(),
        std::fs::read_to_string(out.join("summary.md")).unwrap(),
    )
}

#[test]
fn anti_restoring_small_gap_designs_are_error_rows_not_ranked() {
    let dir = tempfile::tempdir().unwrap();
    let (csv, md) = run(dir.path(), "0.1, 0.2, 0.3, 1.5");
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert_eq!(rows.len(), 4, "{csv}");
    for row in &rows[..3] {
        assert!(
            row.contains("unphysical static result") && !row.ends_with(','),
            "{row}"
        );
    }
    // the prototype's gap passes: restoring, positive pull-out at a positive twist
    let ok: Vec<&str> = rows[3].split(',').collect();
    assert!(ok.last().unwrap().is_empty(), "{}", rows[3]);
    let num = |i: usize| ok[i].parse::<f64>().unwrap();
    // stiffness, slip torque, pull-out twist (after point, air gap, alpha)
    assert!(num(3) > 0.0 && num(4) > 0.0 && num(5) > 0.0, "{}", rows[3]);
    // summary: 3 failed, and no failed point ranked
    assert!(md.contains("4 design points, 3 failed"), "{md}");
    for line in md
        .lines()
        .filter(|l| l.starts_with("| ") && !l.starts_with("| point"))
    {
        assert!(line.starts_with("| 3 |"), "{line}");
    }
}

/// Design 969 of the 1 000-design sweep (gap 2.6 mm, 52° limbs, 10 mm magnets, α = 30°): at
/// θh = 5° the network's torque steps by 3.7·10⁻⁴ N·m inside ±10⁻⁵ rad of alignment (a limb edge
/// on a face boundary), and the 10⁻⁵ rad central difference made the row's stiffness
/// −1.53 N·m/rad. The row's stiffness is the slope of the torque curve: the mean over 72
/// propeller angles of the ±1° central difference of `studies torque` (another map of the same
/// network, 0.632 N·m/rad), to 3 %.
#[test]
fn a_torque_step_at_alignment_does_not_make_the_stiffness_negative() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(DESIGN, dir.path().join("chocron2014.toml")).unwrap();
    let study = dir.path().join("s.toml");
    std::fs::write(
        &study,
        "name = \"s\"\nbase_design = \"chocron2014.toml\"\n[models]\ncoupling = \"reluctance\"\n\
         [sweep]\n\"magnetics.air_gap_mm\" = [2.6]\n\"magnetics.limb_span_deg\" = [52.0]\n\
         \"magnetics.magnet_thickness_mm\" = [10.0]\n[metrics]\ncompute = [\"stiffness_nm_per_rad\"]\nalpha_deg = [30]\n",
    )
    .unwrap();
    let out = dir.path().join("out");
    let r = Command::cargo_bin("studies")
        .unwrap()
        .args(["run", "-q"])
        .arg(&study)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let row: Vec<&str> = csv.lines().nth(1).unwrap().split(',').collect();
    // point, gap, limb, thickness, alpha, stiffness, error
    let k: f64 = row[5].parse().unwrap_or_else(|_| panic!("{csv}"));
    let thetas: Vec<String> = (0..72).map(|j| (5 * j).to_string()).collect();
    let t = Command::cargo_bin("studies")
        .unwrap()
        .args([
            "torque",
            DESIGN,
            "--coupling",
            "reluctance",
            "--alpha-deg",
            "30",
        ])
        .args([
            "--set",
            "magnetics.air_gap_mm=2.6",
            "--set",
            "magnetics.limb_span_deg=52",
        ])
        .args([
            "--set",
            "magnetics.magnet_thickness_mm=10",
            "--step-deg",
            "1",
        ])
        .arg("--theta-h-deg")
        .arg(thetas.join(","))
        .output()
        .unwrap();
    assert!(t.status.success(), "{}", String::from_utf8_lossy(&t.stderr));
    let text = String::from_utf8(t.stdout).unwrap();
    let (mut plus, mut minus) = (0.0, 0.0);
    for l in text.lines().skip(1) {
        let c: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
        if c[2] == 1.0 {
            plus += c[4];
        } else if c[2] == -1.0 {
            minus += c[4];
        }
    }
    let slope = (plus - minus) / 72.0 / (2.0 * 1f64.to_radians());
    assert!(slope > 0.5, "{slope}");
    assert!((k - slope).abs() < 0.03 * slope, "row {k} vs curve {slope}");
}
