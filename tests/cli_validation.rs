//! Inputs that are syntactically fine but physically impossible are refused by `studies check`
//! (exit 2, one line naming the file, the line and the key), before any model runs; an error in a
//! `--set` value names `--set`, not a line of the file.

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

/// Replaces the `value = …` of the line starting with `key =` by `value`.
fn with_value(text: &str, key: &str, value: &str) -> String {
    let mut out = String::new();
    for l in text.lines() {
        if l.starts_with(&format!("{key} =")) {
            let start = l.find("value = ").expect("sourced value") + "value = ".len();
            let end = start + l[start..].find(',').expect("value, source");
            out.push_str(&format!("{}{value}{}", &l[..start], &l[end..]));
        } else {
            out.push_str(l);
        }
        out.push('\n');
    }
    assert_ne!(out, format!("{text}\n"), "{key} not found");
    out
}

/// Runs `studies <args> FILE` on `text`; asserts exit 2 and a one-line message; (file, stderr).
fn refused(text: &str, args: &[&str]) -> (String, String) {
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
    assert_eq!(out.status.code(), Some(2), "expected exit 2: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(stderr.trim().lines().count(), 1, "one message: {stderr}");
    (path.display().to_string(), stderr)
}

/// `check` refuses `key = value` with a message naming the file, the key's line and the key, and
/// containing `why`.
fn check_refuses(key: &str, value: &str, why: &str) {
    check_refuses_in(&original(), key, value, why);
}

fn check_refuses_in(original: &str, key: &str, value: &str, why: &str) {
    let text = with_value(original, key, value);
    let (file, err) = refused(&text, &["check"]);
    let line = line_of(&text, &format!("{key} ="));
    assert!(err.contains(&file), "{err}");
    assert!(err.contains(&format!("line {line}:")), "{err}");
    assert!(
        err.contains(&format!("`magnetics.{key}`")) || err.contains(key),
        "{err}"
    );
    assert!(err.contains(why), "{key} = {value}: {err}");
}

#[test]
fn air_gap_out_of_range_against_the_sphere_is_refused_by_check() {
    check_refuses("air_gap_mm", "1e-12", "sphere_radius_mm");
    check_refuses("air_gap_mm", "1e9", "sphere_radius_mm");
}

#[test]
fn implausible_flux_leakage_factor_is_refused_with_the_reason() {
    // the prototype no longer sets the factor (nothing is calibrated): a user adds it
    let text = original().replacen(
        "[magnetics]\n",
        "[magnetics]\nflux_leakage_factor = { value = 1.0, source = \"user\" }\n",
        1,
    );
    check_refuses_in(&text, "flux_leakage_factor", "1e3", "leakage");
}

#[test]
fn limbs_as_wide_as_the_pitch_are_refused_and_wider_than_the_pole_faces_are_valid() {
    // neighbouring limbs would touch: a physical reason
    check_refuses("limb_span_deg", "90", "wider than the pitch");
    // a limb tip over the magnets is a valid design (the mesh level evaluates it)
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("design.toml");
    std::fs::write(&path, with_value(&original(), "limb_span_deg", "75")).unwrap();
    Command::cargo_bin("studies")
        .unwrap()
        .arg("check")
        .arg(&path)
        .assert()
        .success();
}

#[test]
fn a_fork_lighter_than_the_propeller_it_carries_is_refused() {
    // I_y23 = fork + propeller: at or below I_x3 the fork body itself would have no inertia
    let text = with_value(&original(), "inertia_y_kg_m2", "1.0e-5");
    let (file, err) = refused(&text, &["check"]);
    assert!(
        err.contains(&file) && err.contains("`fork.inertia_y_kg_m2`"),
        "{err}"
    );
    assert!(
        err.contains(&format!("line {}:", line_of(&text, "inertia_y_kg_m2 ="))),
        "{err}"
    );
    assert!(err.contains("propeller.inertia_x_kg_m2"), "{err}");
}

#[test]
fn huge_resistance_is_refused_by_check() {
    let text = with_value(&original(), "resistance_ohm", "1e308");
    let (file, err) = refused(&text, &["check"]);
    assert!(
        err.contains(&file) && err.contains("`motor.resistance_ohm`"),
        "{err}"
    );
    assert!(
        err.contains(&format!("line {}:", line_of(&text, "resistance_ohm ="))),
        "{err}"
    );
}

#[test]
fn a_bad_set_value_names_set_not_the_file_line() {
    for cmd in ["simulate", "torque"] {
        let (file, err) = refused(&original(), &[cmd, "--set", "motor.resistance_ohm=-1"]);
        assert!(err.contains("--set motor.resistance_ohm=-1"), "{err}");
        assert!(err.contains("motor.resistance_ohm"), "{err}");
        assert!(!err.contains("line "), "cites a line of the file: {err}");
        assert!(!err.contains(&file), "blames the file: {err}");
    }
    let (_, err) = refused(&original(), &["simulate", "--set", "fem_fit.pole_count=5"]);
    assert!(
        err.contains("--set fem_fit.pole_count=5") && err.contains("even"),
        "{err}"
    );
    assert!(!err.contains("line "), "{err}");
}

/// Degenerate values that pass a "> 0" or "< 90°" check but describe no device are refused
/// with their documented bounds (docs/design-file.md, docs/study-file.md): an armature resistance
/// of 1e-300 Ω (bound 1e-4 Ω), a remanence of 1e-300 T (bound 0.05 T), and a study at α = 89.9°
/// (bound 60°, twice the reconfiguration range), each exit 2 naming the key.
#[test]
fn degenerate_resistance_remanence_and_alpha_are_refused_with_their_bounds() {
    for (set, key, bound) in [
        (
            "motor.resistance_ohm=1e-300",
            "motor.resistance_ohm",
            "1e-4",
        ),
        (
            "magnetics.remanence_t=1e-300",
            "magnetics.remanence_t",
            "0.05",
        ),
    ] {
        let out = Command::cargo_bin("studies")
            .unwrap()
            .args(["torque", DESIGN, "--coupling", "reluctance", "--set", set])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{set}: {err}");
        assert!(err.contains(key) && err.contains(bound), "{set}: {err}");
    }
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(DESIGN, dir.path().join("chocron2014.toml")).unwrap();
    let study = dir.path().join("s.toml");
    std::fs::write(
        &study,
        "name = \"s\"\nbase_design = \"chocron2014.toml\"\n[sweep]\n\"motor.inertia_kg_m2\" = [1e-5, 2e-5]\n[metrics]\nalpha_deg = [0, 89.9]\n",
    )
    .unwrap();
    let out = Command::cargo_bin("studies")
        .unwrap()
        .arg("run")
        .arg(&study)
        .arg("--out")
        .arg(dir.path().join("out"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("metrics.alpha_deg") && err.contains("60"),
        "{err}"
    );
}
