//! Bad input through the command line: a non-zero exit and one clear message naming the file,
//! the line where known, and the field. Never a panic.

use assert_cmd::Command;

const DESIGN: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/geometry/chocron2014.toml");

fn original() -> String {
    std::fs::read_to_string(DESIGN).unwrap()
}

fn line_of(text: &str, prefix: &str) -> usize {
    text.lines()
        .position(|l| l.starts_with(prefix))
        .expect("line present")
        + 1
}

/// Writes `text` to a temporary design file, runs `studies <args> FILE`, returns (file, stderr).
fn run_on(text: &str, args: &[&str]) -> (String, String) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("design.toml");
    std::fs::write(&path, text).unwrap();
    let out = Command::cargo_bin("studies")
        .unwrap()
        .args(args)
        .arg(&path)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(!out.status.success(), "expected failure: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(stderr.trim().lines().count(), 1, "one message: {stderr}");
    (path.display().to_string(), stderr)
}

#[test]
fn toml_syntax_error_names_file_and_line() {
    let text = original().replace("pole_count = 4", "pole_count = = 4");
    let (file, err) = run_on(&text, &["check"]);
    assert!(
        err.contains(&file) && err.contains(&format!("line {}", line_of(&text, "pole_count"))),
        "{err}"
    );
}

#[test]
fn unknown_key_names_file_line_and_key() {
    let text = original().replace("inductance_h =", "inductanse_h =");
    let (file, err) = run_on(&text, &["simulate"]);
    assert!(err.contains(&file) && err.contains("inductanse_h"), "{err}");
    assert!(
        err.contains(&format!("line {}", line_of(&text, "inductanse_h"))),
        "{err}"
    );
}

#[test]
fn negative_inertia_names_field_and_line() {
    let text = original().replace("inertia_kg_m2 = { value = ", "inertia_kg_m2 = { value = -");
    let (file, err) = run_on(&text, &["torque"]);
    assert!(
        err.contains(&file) && err.contains("motor.inertia_kg_m2"),
        "{err}"
    );
    assert!(
        err.contains(&format!("line {}", line_of(&text, "inertia_kg_m2"))),
        "{err}"
    );
}

#[test]
fn nan_value_names_field() {
    let text = original().replace(
        "max_torque_nm = { value = 0.40",
        "max_torque_nm = { value = nan",
    );
    let (_, err) = run_on(&text, &["check"]);
    assert!(
        err.contains("servo.max_torque_nm") && err.contains("finite"),
        "{err}"
    );
    assert!(
        err.contains(&format!("line {}", line_of(&text, "max_torque_nm"))),
        "{err}"
    );
}

#[test]
fn alpha_beyond_90_deg_is_rejected() {
    let (_, err) = run_on(&original(), &["simulate", "--alpha-deg", "95"]);
    assert!(err.contains("--alpha-deg") && err.contains("90"), "{err}");
    let (_, err) = run_on(&original(), &["torque", "--alpha-deg", "0,-91"]);
    assert!(err.contains("--alpha-deg"), "{err}");
}

#[test]
fn non_positive_duration_is_rejected() {
    for d in ["0", "-2"] {
        let (_, err) = run_on(&original(), &["simulate", "--duration", d]);
        assert!(err.contains("--duration") && err.contains("> 0"), "{err}");
    }
}

#[test]
fn missing_file_and_bad_override_are_clear() {
    let out = Command::cargo_bin("studies")
        .unwrap()
        .args(["check", "no/such/design.toml"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("no/such/design.toml"));
    let (_, err) = run_on(
        &original(),
        &["simulate", "--set", "motor.resistanse_ohm=2"],
    );
    assert!(err.contains("resistanse_ohm"), "{err}");
}
