//! Readable reports of `studies run magnet_count.toml`: `summary.md` gives 4 significant digits
//! and units; its ripple ranking leaves out the α = 0 rows (zero by symmetry) and says so; the
//! plots label their axes with units, colour the points by the other swept variable (α) with a
//! legend beside the plot area, and `torque_twist.svg` names each design by its swept values.

use assert_cmd::Command;

#[test]
fn magnet_count_summary_and_plots_are_readable() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let r = Command::cargo_bin("studies")
        .unwrap()
        .args([
            "run",
            concat!(env!("CARGO_MANIFEST_DIR"), "/studies/magnet_count.toml"),
        ])
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let md = std::fs::read_to_string(out.join("summary.md")).unwrap();
    // 4 significant digits: no cell with more than 4 digits after the leading zeros
    for line in md
        .lines()
        .filter(|l| l.starts_with("| ") && !l.starts_with("| point"))
    {
        for cell in line.split('|').map(str::trim).filter(|c| !c.is_empty()) {
            let digits: String = cell
                .split('e')
                .next()
                .unwrap()
                .chars()
                .filter(|c| c.is_ascii_digit())
                .collect();
            let significant = digits.trim_start_matches('0');
            assert!(significant.len() <= 4, "{cell} in {line}");
        }
    }
    assert!(
        md.contains("stiffness [N·m/rad]") && md.contains("slip_torque [N·m]"),
        "{md}"
    );
    assert!(
        md.contains("limb_span [deg]") && md.contains("alpha [deg]"),
        "{md}"
    );
    // ripple: α = 0 rows left out, and said so
    let ripple = md.split("## Best by `torque_ripple_pct`").nth(1).unwrap();
    let ripple = ripple.split("\n## ").next().unwrap();
    assert!(ripple.contains("rows at α = 0 are left out"), "{ripple}");
    let rows: Vec<&str> = ripple
        .lines()
        .filter(|l| l.starts_with("| ") && !l.starts_with("| point"))
        .collect();
    assert_eq!(rows.len(), 3, "{ripple}");
    for row in rows {
        let cells: Vec<&str> = row.split('|').map(str::trim).collect();
        // | point | pole_count | limb_span | thickness | alpha | ripple |
        assert_eq!(cells[5], "30", "{row}");
    }
    // plots: units on the axes, one colour per α with a legend
    let plot = std::fs::read_to_string(
        out.join("plots/stiffness_nm_per_rad__vs__magnetics.pole_count.svg"),
    )
    .unwrap();
    assert!(plot.contains("stiffness [N·m/rad]"), "axis label");
    assert!(
        plot.contains("alpha = 0 deg") && plot.contains("alpha = 30 deg"),
        "legend by alpha"
    );
    assert!(!plot.contains("stiffness_nm_per_rad"));
    let curves = std::fs::read_to_string(out.join("plots/torque_twist.svg")).unwrap();
    assert!(curves.contains("pole_count = 6"), "designs by swept values");
    assert!(!curves.contains("point 4"));
    assert!(curves.contains("twist [deg]") && curves.contains("propeller torque [N·m]"));
}
