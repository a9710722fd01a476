//! The underwater design, its bad inputs through the command line, the slip event line of
//! `studies simulate`, and `studies run studies/underwater.toml` with its slip boundary.

use assert_cmd::Command;
use rmct_core::{Design, Projection};
use rmct_hydro::operating::steady_state;
use rmct_hydro::{BSeries, OpenWaterCurves, OpenWaterPropeller};

const PROTOTYPE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/geometry/chocron2014.toml");
const UNDERWATER: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/geometry/chocron2014_underwater.toml"
);
const STUDY: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/studies/underwater.toml");

fn read(p: &str) -> String {
    std::fs::read_to_string(p).unwrap()
}

#[test]
fn the_underwater_design_is_the_prototype_plus_a_propeller() {
    let mut u = Design::from_toml_str(&read(UNDERWATER)).unwrap();
    let p = Design::from_toml_str(&read(PROTOTYPE)).unwrap();
    let h = u.propeller.hydro.take().expect("[propeller.hydro]");
    assert_eq!((h.blade_count, h.diameter_mm.value), (Some(4), 80.0));
    u.name = p.name.clone();
    u.description = p.description.clone();
    assert_eq!(
        u, p,
        "geometry/chocron2014_underwater.toml drifted from the prototype"
    );
}

/// Writes `text` as a design (and `extra` files beside it), runs `studies <args> DESIGN`,
/// returns (design path, exit code, stderr).
fn run_on(text: &str, extra: &[(&str, &str)], args: &[&str]) -> (String, Option<i32>, String) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("design.toml");
    std::fs::write(&path, text).unwrap();
    for (name, body) in extra {
        std::fs::write(dir.path().join(name), body).unwrap();
    }
    let out = Command::cargo_bin("studies")
        .unwrap()
        .args(args)
        .arg(&path)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(!stderr.contains("panicked"), "{stderr}");
    (path.display().to_string(), out.status.code(), stderr)
}

fn line_of(text: &str, prefix: &str) -> usize {
    text.lines().position(|l| l.starts_with(prefix)).unwrap() + 1
}

#[test]
fn negative_diameter_is_refused_with_file_line_and_key() {
    let text = read(UNDERWATER).replace(
        "diameter_mm = { value = 80.0",
        "diameter_mm = { value = -80.0",
    );
    let (file, code, err) = run_on(&text, &[], &["check"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains(&file) && err.contains("propeller.hydro.diameter_mm"),
        "{err}"
    );
    assert!(
        err.contains(&format!("line {}", line_of(&text, "diameter_mm"))),
        "{err}"
    );
    assert!(err.contains("> 0"), "{err}");
}

#[test]
fn one_blade_is_refused_naming_the_validity_range() {
    let text = read(UNDERWATER).replace("blade_count = 4", "blade_count = 1");
    let (file, code, err) = run_on(&text, &[], &["simulate", "--duration", "0.01"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains(&file) && err.contains("propeller.hydro.blade_count"),
        "{err}"
    );
    assert!(
        err.contains("between 2 and 7") && err.contains("refused"),
        "{err}"
    );
    assert!(
        err.contains(&format!("line {}", line_of(&text, "blade_count"))),
        "{err}"
    );
}

#[test]
fn a_table_with_non_monotone_j_is_refused_with_its_file_and_line() {
    let text = read(UNDERWATER).replace(
        "blade_count = 4\n",
        "table = \"kt_kq.csv\"\nblade_count = 4\n",
    );
    let table =
        "J,K_T,K_Q\n# B4-70, P/D 1.0\n0.0,0.455,0.0675\n0.6,0.226,0.0373\n0.5,0.271,0.0434\n";
    let (_, code, err) = run_on(&text, &[("kt_kq.csv", table)], &["check"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("kt_kq.csv:5:") && err.contains("non-monotone"),
        "{err}"
    );
    // the same table in order is accepted, and a missing table file is an error naming it
    let good = "J,K_T,K_Q\n0.0,0.455,0.0675\n0.5,0.271,0.0434\n0.6,0.226,0.0373\n";
    let (_, code, err) = run_on(&text, &[("kt_kq.csv", good)], &["check"]);
    assert_eq!(code, Some(0), "{err}");
    let (_, code, err) = run_on(&text, &[], &["check"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("kt_kq.csv"), "{err}");
}

#[test]
fn simulate_writes_the_thrust_columns_and_a_slip_event_line() {
    // 12 V with a 160 mm propeller: the closed-form load is 1.5× the pull-out torque
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("ts.csv");
    let out = Command::cargo_bin("studies")
        .unwrap()
        .args(["simulate", UNDERWATER, "--voltage", "12", "--duration", "1"])
        .args(["--set", "propeller.hydro.diameter_mm=160", "--out"])
        .arg(&csv)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(err.contains("event: slip t="), "{err}");
    assert!(
        err.contains("slip margin (closed form, worst alpha of the scenario): 0.6"),
        "{err}"
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let header = text.lines().next().unwrap();
    for c in [
        "thrust_n",
        "thrust_axial_n",
        "thrust_lateral_n",
        "hydro_torque_nm",
    ] {
        assert!(header.split(',').any(|h| h == c), "{header}");
    }
    // 6.44 V with the 80 mm propeller keeps synchronism: no event
    let out = Command::cargo_bin("studies")
        .unwrap()
        .args(["simulate", UNDERWATER, "--duration", "1", "--out"])
        .arg(&csv)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success() && !err.contains("event:"), "{err}");
}

/// Closed-form slip boundary: the diameter at which the steady coupling torque equals the
/// pull-out torque `p_nm` at (U, α), paper projection, bisection on D [mm].
fn closed_form_boundary_mm(d: &Design, u: f64, alpha: f64, p_nm: f64) -> f64 {
    let prop = |dm: f64| {
        OpenWaterPropeller::new(
            OpenWaterCurves::BSeries {
                series: BSeries::new(4, 1.0, 0.7),
                viscosity_m2_per_s: None,
            },
            dm,
            1025.0,
            0.0,
        )
    };
    let (mut a, mut b) = (0.02, 0.4);
    for _ in 0..60 {
        let m = 0.5 * (a + b);
        let s = steady_state(d, Some(&prop(m)), 0.0, Projection::Paper, alpha, u).unwrap();
        if s.coupling_torque_nm < p_nm {
            a = m
        } else {
            b = m
        }
    }
    500.0 * (a + b)
}

#[test]
fn the_underwater_study_runs_and_names_the_slip_boundary() {
    let dir = tempfile::tempdir().unwrap();
    let out = Command::cargo_bin("studies")
        .unwrap()
        .args(["run", STUDY, "--jobs", "2", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let md = std::fs::read_to_string(dir.path().join("summary.md")).unwrap();
    assert!(md.contains("## Slip boundary"), "{md}");
    assert!(dir.path().join("plots/slip_boundary.svg").exists());
    // at 6.44 V no swept diameter slips: the sweep's end is no boundary, and both say so
    assert!(
        md.contains("| 6.44 | 0 | 200.0 (sweep's end) | none slips |"),
        "{md}"
    );
    let svg = std::fs::read_to_string(dir.path().join("plots/slip_boundary.svg")).unwrap();
    assert!(
        svg.contains("no slip up to the sweep&apos;s end"),
        "slip boundary legend"
    );
    let row = md
        .lines()
        .find(|l| l.starts_with("| 12.00 | 0 |"))
        .unwrap_or_else(|| panic!("{md}"));
    let cells: Vec<&str> = row.split('|').map(str::trim).collect();
    let (kept, slipping, interp): (f64, f64, f64) = (
        cells[3].parse().unwrap(),
        cells[4].parse().unwrap(),
        cells[5].parse().unwrap(),
    );
    let d = Design::from_toml_str(&read(UNDERWATER)).unwrap();
    let exact = closed_form_boundary_mm(&d, 12.0, 0.0, 0.23);
    eprintln!("12 V, α = 0: kept {kept} mm, slips {slipping} mm, interpolated {interp} mm, closed form {exact:.2} mm");
    // the dynamic runs bracket the closed-form boundary, and the interpolation is close to it
    assert!(
        kept <= exact && exact <= slipping,
        "{kept} {exact} {slipping}"
    );
    assert!((interp - exact).abs() < 0.02 * exact, "{interp} vs {exact}");
}
