"""Ctrl-C during a sweep: KeyboardInterrupt, the finished rows kept, and a resume that loses
nothing (the final files are those of an uninterrupted run)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import rmct
from bits import assert_same_bits, read_csv
from conftest import ROOT

# magnet_count at four angles: 24 reluctance points, a few seconds at one job
STUDY = (ROOT / "studies" / "magnet_count.toml").read_text().replace(
    'name = "magnet_count"', 'name = "magnet_count_4a"'
).replace("alpha_deg = [0, 30]", "alpha_deg = [0, 10, 20, 30]")

CHILD = """
import sys, rmct
try:
    rmct.run_study(sys.argv[1], out=sys.argv[2], jobs=1)
except KeyboardInterrupt:
    print("interrupted", flush=True)
    sys.exit(130)
print("finished", flush=True)
"""


def data_rows(csv: Path) -> int:
    if not csv.is_file():
        return 0
    return max(csv.read_text().count("\n") - 1, 0)


def test_ctrl_c_keeps_rows_and_resume_completes(tmp_path):
    study = tmp_path / "magnet_count_4a.toml"
    study.write_text(STUDY)
    out = tmp_path / "run"
    child = subprocess.Popen([sys.executable, "-c", CHILD, str(study), str(out)], cwd=ROOT,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while data_rows(out / "results.csv") < 2 and time.monotonic() < deadline and child.poll() is None:
        time.sleep(0.05)
    assert child.poll() is None, "the run ended before it could be interrupted"
    child.send_signal(signal.SIGINT)
    stdout, stderr = child.communicate(timeout=120)
    assert child.returncode == 130, (stdout, stderr)
    assert stdout.strip() == "interrupted"
    kept_text = (out / "results.csv").read_text()
    kept = data_rows(out / "results.csv")
    assert 2 <= kept < 24
    assert not (out / "summary.md").exists()  # reports only for a complete table
    df, info = rmct.run_study(study, out=out, jobs=2, resume=True, info=True)
    assert info["resumed"] == kept and info["evaluated"] == 24 - kept
    assert not info["interrupted"]
    # nothing lost: the kept rows are still there, and the files are an uninterrupted run's
    final = (out / "results.csv").read_text()
    assert final.startswith(kept_text)
    fresh = tmp_path / "fresh"
    ref = rmct.run_study(study, out=fresh, jobs=2)
    assert final == (fresh / "results.csv").read_text()
    assert (out / "results.jsonl").read_bytes() == (fresh / "results.jsonl").read_bytes()
    assert_same_bits(df, ref)
    assert_same_bits(df, read_csv(out / "results.csv"))
    assert list(df.point) == list(range(24))
