"""The DataFrames hold the command line's values, bit for bit, and the laws' numbers."""

from __future__ import annotations

import math

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import rmct
from bits import assert_same_bits, read_csv
from conftest import ROOT, cli

DESIGN = "geometry/chocron2014.toml"
TORQUE_COLUMNS = [
    "alpha_deg",
    "theta_h_deg",
    "twist_deg",
    "motor_torque_nm",
    "propeller_torque_nm",
    "fork_torque_nm",
]


def test_torque_fem_fit_is_eq15():
    # eq. 15 with the paper's fit: peak A·N/2 = 0.23 N·m at 22.5 deg twist (N = 4), and the
    # curve is odd in the twist at alpha = 0
    df = rmct.torque(DESIGN, alpha_deg=[0.0, 30.0], coupling="fem-fit")
    assert list(df.columns) == TORQUE_COLUMNS
    assert all(df[c].dtype == np.float64 for c in df.columns)
    at0 = df[df.alpha_deg == 0.0]
    peak = at0.loc[at0.propeller_torque_nm.idxmax()]
    assert math.isclose(peak.propeller_torque_nm, 0.23, rel_tol=1e-12)
    assert peak.twist_deg == 22.5
    assert np.allclose(at0.propeller_torque_nm.to_numpy(), -at0.propeller_torque_nm.to_numpy()[::-1], atol=1e-15)
    # the twist spans one period, -45..45 deg in 0.5 deg steps, for each alpha
    assert len(df) == 2 * 181
    assert df.twist_deg.min() == -45.0 and df.twist_deg.max() == 45.0


def test_torque_equals_cli_bitwise(studies, tmp_path):
    out = tmp_path / "torque.csv"
    cli(studies, "torque", DESIGN, "--coupling", "reluctance", "--alpha-deg", "0,30",
        "--theta-h-deg", "0,10", "--step-deg", "3", "--set", "motor.resistance_ohm=1.6", "--out", str(out))
    df = rmct.torque(DESIGN, alpha_deg=[0, 30], theta_h_deg=[0, 10], step_deg=3,
                     set={"motor.resistance_ohm": 1.6})
    assert_same_bits(df, read_csv(out))
    # the reluctance network restores: the propeller torque has the sign of the twist near 0
    small = df[(df.alpha_deg == 0) & (df.twist_deg.abs() <= 9) & (df.twist_deg != 0)]
    assert (np.sign(small.propeller_torque_nm) == np.sign(small.twist_deg)).all()


def test_simulate_equals_cli_bitwise(studies, tmp_path):
    out = tmp_path / "ts.csv"
    cli(studies, "simulate", DESIGN, "--voltage", "6.44", "--alpha-deg", "0", "--alpha-to-deg", "20",
        "--alpha-move-at", "0.2", "--duration", "0.6", "--out", str(out))
    df, info = rmct.simulate(DESIGN, voltage_v=6.44, alpha_deg=0, alpha_to_deg=20,
                             alpha_move_at_s=0.2, duration_s=0.6, info=True)
    expected = read_csv(out)
    assert_same_bits(df, expected)
    assert all(df[c].dtype == np.float64 for c in df.columns)
    assert df.columns[0] == "t_s" and "omega_m_rpm" in df.columns
    assert df.bushing_friction_nm.isna().all()  # the reduced model has no bushing
    assert info["slip"] is None
    # sampled every millisecond from 0 to the duration
    assert len(df) == 601 and df.t_s.iloc[-1] == 0.6


def test_simulate_step_response_is_fig10():
    # the paper's step response (Fig. 10): 885 r/min and 575 mA in steady state at 6.44 V
    df = rmct.simulate(DESIGN, voltage_v=6.44, duration_s=3.0)
    end = df[df.t_s >= 2.5]
    assert abs(end.omega_m_rpm.mean() - 885) < 10
    assert abs(end.current_a.mean() - 0.575) < 0.01


def test_run_study_magnet_count_equals_cli_bitwise(studies, tmp_path):
    cli_dir, py_dir = tmp_path / "cli", tmp_path / "py"
    cli(studies, "run", "magnet_count", "--out", str(cli_dir), "--quiet", check=False)
    df, info = rmct.run_study("magnet_count", out=py_dir, jobs=2, info=True)
    expected = read_csv(cli_dir / "results.csv")
    assert_same_bits(df, expected)
    # the run directory is the command line's, byte for byte
    for name in ["results.csv", "results.jsonl", "summary.md"]:
        assert (py_dir / name).read_bytes() == (cli_dir / name).read_bytes(), name
    assert info["points"] == 12 and info["evaluated"] == 12 and not info["interrupted"]
    # dtypes: point and the pole count are integers, the other parameters and metrics floats
    assert df.point.dtype == np.int64
    assert df["magnetics.pole_count"].dtype == np.int64
    assert df["magnetics.magnet_thickness_mm"].dtype == np.float64
    assert df["operating.alpha_deg"].dtype == np.float64
    assert df.stiffness_nm_per_rad.dtype == np.float64
    assert df.error.dtype == object and df.error.isna().all()
    assert list(df.columns[:4]) == ["point", "magnetics.pole_count", "magnetics.limb_span_deg",
                                    "magnetics.magnet_thickness_mm"]
    # without `out`: the same rows, nothing left behind
    assert_same_bits(rmct.run_study("studies/magnet_count.toml", jobs=1), df)


def test_evaluate_is_a_study_row(tmp_path):
    # magnet_count's N = 4 rows are exactly the base design (the study file says so)
    rows = rmct.run_study("magnet_count", jobs=2)
    metrics = [c for c in rows.columns[5:] if c != "error"]
    for alpha in (0.0, 30.0):
        got = rmct.evaluate(DESIGN, metrics, alpha_deg=alpha, coupling="reluctance")
        row = rows[(rows["magnetics.pole_count"] == 4) & (rows["operating.alpha_deg"] == alpha)].iloc[0]
        assert got["error"] is None
        for m in metrics:
            assert got[m] == row[m], (alpha, m)
    # the FEM fit's stiffness at alpha = 0 (eq. 15): 0.92 N·m/rad
    fit = rmct.evaluate(DESIGN, ["stiffness_nm_per_rad"], coupling="fem-fit")
    assert abs(fit["stiffness_nm_per_rad"] - 0.92) < 1e-3


def test_compare_fem_table_against_fit(studies, tmp_path):
    table = "tests/data/fem/coupling3d_n4_linear.csv"
    points, md, summary = rmct.compare(table, DESIGN, coupling_b="fem-fit")
    cli(studies, "compare", table, DESIGN, "--coupling-b", "fem-fit", "--out-dir", str(tmp_path))
    assert_same_bits(points, read_csv(tmp_path / "compare.csv"))
    assert md == (tmp_path / "compare.md").read_text()
    assert summary["pose_count"] == 24 == len(points)
    # the README's numbers: RMS difference 18.6 % of the FEM peak 0.2395 N·m
    assert abs(summary["rms_propeller_pct"] - 18.6) < 0.05
    assert abs(summary["reference_peak_nm"] - 0.2395) < 5e-5


N6 = {"magnetics.pole_count": 6, "magnetics.limb_span_deg": 36.666667,
      "magnetics.magnet_thickness_mm": 5.333333}  # magnet_count's N = 6 row


def test_design_load_set_and_check(studies):
    d = rmct.load_design(DESIGN, set={"motor.resistance_ohm": 1.6, **N6})
    assert d.name == "chocron2014" and d.path.name == "chocron2014.toml"
    assert d.overrides == ["motor.resistance_ohm=1.6", "magnetics.pole_count=6",
                           "magnetics.limb_span_deg=36.666667", "magnetics.magnet_thickness_mm=5.333333"]
    values = d.to_dict()
    assert values["motor"]["resistance_ohm"]["value"] == 1.6
    assert values["magnetics"]["pole_count"] == 6
    assert values["magnetics"]["magnet_thickness_mm"]["value"] == 5.333333
    # check() is `studies check`'s printout of the resolved design, with the overrides
    assert rmct.check(DESIGN).strip() == cli(studies, "check", DESIGN).stdout.strip()
    assert "[motor.resistance_ohm]\nvalue = 1.6\n" in rmct.check(d)
    d2 = d.with_set({"motor.resistance_ohm": 2.0})
    assert d2.overrides[-1] == "motor.resistance_ohm=2.0"
    assert d2.to_dict()["motor"]["resistance_ohm"]["value"] == 2.0
    assert d.to_dict()["motor"]["resistance_ohm"]["value"] == 1.6  # the first one is unchanged
    # a Design object and a path give the same rows; so do `set` and the CLI's --set
    base = rmct.torque(DESIGN, coupling="fem-fit")
    assert_same_bits(rmct.torque(rmct.load_design(DESIGN), coupling="fem-fit"), base)
    # the overrides reach the model: N = 6 magnets give a twist period of 360/6 = 60 deg
    six = rmct.torque(d, alpha_deg=[0], step_deg=2.0)
    assert six.twist_deg.min() == -30.0 and six.twist_deg.max() == 30.0


def test_metric_names():
    names = rmct.metric_names()
    assert "stiffness_nm_per_rad" in names and "speed_rpm" in names
    assert len(names) == len(set(names))


def test_set_values_are_the_cli_set_arguments():
    assert rmct.set_values({"magnetics.pole_count": 6, "motor.resistance_ohm": 0.1,
                            "models.coupling": "fem-fit", "bushing.enabled": True}) == [
        "magnetics.pole_count=6", "motor.resistance_ohm=0.1", 'models.coupling="fem-fit"',
        "bushing.enabled=true"]
    # a float is written in shortest round-trip form: the Rust side reads the same f64
    x = 0.1 + 0.2
    assert rmct.set_values({"motor.resistance_ohm": x}) == ["motor.resistance_ohm=0.30000000000000004"]
    d = rmct.load_design(DESIGN, set={"motor.resistance_ohm": x})
    assert d.to_dict()["motor"]["resistance_ohm"]["value"] == x
    assert rmct.set_values(None) == [] and rmct.set_values({}) == []
    with pytest.raises(rmct.DesignError) as e:
        rmct.set_values({"motor.resistance_ohm": [1.0]})
    assert e.value.key == "motor.resistance_ohm"


def test_find_study_and_design_text(tmp_path):
    assert rmct.find_study("magnet_count") == Path("studies/magnet_count.toml")
    assert rmct.find_study("magnet_count.toml") == Path("studies/magnet_count.toml")
    assert rmct.find_study("studies/magnet_count.toml") == Path("studies/magnet_count.toml")
    with pytest.raises(rmct.DesignError) as e:
        rmct.find_study("no_such_study")
    assert e.value.file == "no_such_study"
    d = rmct.load_design(DESIGN)
    assert d.source == Path(DESIGN).read_text()
    assert d.describe() == rmct.check(DESIGN)
    assert "chocron2014" in repr(d)
    d.validate()  # no [coupling_table]: nothing more to check


def small_optimisation(tmp_path):
    """optimize_gap_limb_magnet with 8 designs x (1 + 2) generations."""
    text = (ROOT / "studies" / "optimize_gap_limb_magnet.toml").read_text()
    text = text.replace("population = 40", "population = 8").replace("generations = 19", "generations = 2")
    text = text.replace('base_design = "chocron2014.toml"',
                        f'base_design = "{(ROOT / "geometry" / "chocron2014.toml").as_posix()}"')
    path = tmp_path / "small_opt.toml"
    path.write_text(text)
    return path


def test_optimize_equals_cli_bitwise(studies, tmp_path):
    path = small_optimisation(tmp_path)
    cli_dir, py_dir = tmp_path / "cli", tmp_path / "py"
    cli(studies, "optimize", str(path), "--out", str(cli_dir), "--quiet", "--jobs", "1")
    front, history, info = rmct.optimize(path, out=py_dir, jobs=2)
    for name in ["front.csv", "history.csv", "convergence.csv", "summary.md"]:
        assert (py_dir / name).read_bytes() == (cli_dir / name).read_bytes(), name
    assert_same_bits(front, read_csv(cli_dir / "front.csv"))
    assert_same_bits(history, read_csv(cli_dir / "history.csv"))
    assert info["evaluations"] == 24 == len(history) and info["front_size"] == len(front) > 0
    assert history.generation.dtype == np.int64 and set(history.generation) == {0, 1, 2}
    assert front["slip_torque_nm@30deg"].dtype == np.float64
    # a resume of a finished run changes nothing
    again, _, info2 = rmct.optimize(path, out=py_dir, jobs=1, resume=True)
    assert_same_bits(again, front) and info2["resumed_generations"] >= 2


def test_optimize_bad_file_raises_design_error(tmp_path):
    path = small_optimisation(tmp_path)
    path.write_text(path.read_text().replace("population = 8", "population = 0"))
    with pytest.raises(rmct.DesignError) as e:
        rmct.optimize(path, out=tmp_path / "o")
    assert e.value.file is not None and "population" in str(e.value)
