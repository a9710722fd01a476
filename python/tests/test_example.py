"""The example script runs and saves its figure."""

from __future__ import annotations

import subprocess
import sys

from conftest import ROOT


def test_magnet_count_example(tmp_path):
    out = tmp_path / "fig.png"
    r = subprocess.run([sys.executable, str(ROOT / "examples" / "python" / "magnet_count.py"), str(out)],
                       cwd=ROOT, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
