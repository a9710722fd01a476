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
