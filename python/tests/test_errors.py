"""Input errors raise rmct.DesignError (a ValueError) with file, line and key, and the
command line's message; other failures rmct.RunError."""

from __future__ import annotations

from pathlib import Path

import pytest

import rmct
from conftest import cli

DESIGN = Path("geometry/chocron2014.toml")


def line_of(text: str, needle: str) -> int:
    return next(i for i, l in enumerate(text.splitlines(), 1) if l.strip().startswith(needle))


def cli_message(studies, *args) -> str:
    r = cli(studies, *args, check=False)
    assert r.returncode == 2, r.stderr
    return r.stderr.strip().splitlines()[-1].removeprefix("error: ")


def test_bad_key_names_file_line_and_key(studies, tmp_path):
    text = DESIGN.read_text().replace("[motor]\n", "[motor]\nbogus_ohm = 1.0\n", 1)
    bad = tmp_path / "bad_key.toml"
    bad.write_text(text)
    with pytest.raises(rmct.DesignError) as e:
        rmct.load_design(bad)
    err = e.value
    assert isinstance(err, ValueError)
    assert err.file == str(bad)
    assert err.line == line_of(text, "bogus_ohm")
    assert "bogus_ohm" in (err.key or "") or "bogus_ohm" in str(err)
    assert str(err) == cli_message(studies, "torque", str(bad), "--coupling", "fem-fit")


def test_bad_value_names_its_line(studies, tmp_path):
    text = DESIGN.read_text()
    lines = text.splitlines(keepends=True)
    n = line_of(text, "resistance_ohm")
    key, _ = lines[n - 1].split("=", 1)
    lines[n - 1] = f"{key}= -3.0\n"
    bad = tmp_path / "bad_value.toml"
    bad.write_text("".join(lines))
    with pytest.raises(rmct.DesignError) as e:
        rmct.torque(bad, coupling="fem-fit")
    assert e.value.line == n
    assert e.value.key == "motor.resistance_ohm"
    assert e.value.file == str(bad)
    assert str(e.value) == cli_message(studies, "torque", str(bad))


def test_bad_file(studies, tmp_path):
    missing = tmp_path / "nope.toml"
    with pytest.raises(rmct.DesignError) as e:
        rmct.load_design(missing)
    assert e.value.file == str(missing) and e.value.line is None
    assert str(e.value) == cli_message(studies, "torque", str(missing))
    garbage = tmp_path / "garbage.toml"
    garbage.write_text('name = "x"\n[motor\n')
    with pytest.raises(rmct.DesignError) as e:
        rmct.load_design(garbage)
    assert e.value.file == str(garbage) and e.value.line == 2


def test_bad_set_key_and_value(studies):
    with pytest.raises(rmct.DesignError) as e:
        rmct.load_design(DESIGN, set={"motor.nope_ohm": 1.0})
    assert e.value.key == "motor.nope_ohm" and e.value.line is None
    assert str(e.value) == cli_message(studies, "torque", str(DESIGN), "--set", "motor.nope_ohm=1.0")
    with pytest.raises(rmct.DesignError) as e:
        rmct.load_design(DESIGN, set={"motor.resistance_ohm": -1.0})
    assert e.value.key == "motor.resistance_ohm"


def test_bad_arguments_name_the_keyword(studies):
    with pytest.raises(rmct.DesignError) as e:
        rmct.torque(DESIGN, alpha_deg=[95.0], coupling="fem-fit")
    assert e.value.key == "alpha_deg"
    assert str(e.value) == cli_message(studies, "torque", str(DESIGN), "--coupling", "fem-fit", "--alpha-deg", "95")
    with pytest.raises(rmct.DesignError) as e:
        rmct.torque(DESIGN, coupling="magic")
    assert e.value.key == "coupling"
    with pytest.raises(rmct.DesignError) as e:
        rmct.simulate(DESIGN, duration_s=-1.0)
    assert e.value.key == "duration_s"
    assert str(e.value) == cli_message(studies, "simulate", str(DESIGN), "--duration", "-1", "--out", "/dev/null")
    with pytest.raises(rmct.DesignError) as e:
        rmct.evaluate(DESIGN, ["no_such_metric"])
    assert e.value.key == "metrics"


def test_bad_study(studies, tmp_path):
    study = tmp_path / "bad.toml"
    study.write_text('name = "bad"\nbase_design = "chocron2014.toml"\n[sweep]\n"motor.resistance_ohm" = []\n')
    with pytest.raises(rmct.DesignError) as e:
        rmct.run_study(study)
    assert e.value.file == str(study) and e.value.line == 4
    assert e.value.key == "sweep.motor.resistance_ohm" or "resistance_ohm" in (e.value.key or "")
    assert str(e.value) in cli_message(studies, "run", str(study), "--out", str(tmp_path / "o"))
    with pytest.raises(rmct.DesignError) as e:
        rmct.run_study("no_such_study")
    assert "no_such_study" in str(e.value)
