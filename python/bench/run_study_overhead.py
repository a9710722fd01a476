"""Overhead of the Python package over the command line on the main job:
``rmct.run_study("magnet_count.toml", out=DIR)`` in-process against
``studies run magnet_count.toml --out DIR --quiet`` (both write the same run directory, with the
same worker count). Runs them alternately, REPEATS times each, and prints the medians.

    python python/bench/run_study_overhead.py [REPEATS]     (from the repository root, with the
                                                              wheel installed and target/release/studies built)

Also times the whole Python process (interpreter start, ``import rmct`` with pandas, the run),
which is what a script pays once; the in-process figure is what a notebook pays per call.
"""

from __future__ import annotations

import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
STUDIES = Path(os.environ.get("RMCT_STUDIES", ROOT / "target" / "release" / "studies"))
JOBS = str(os.cpu_count() or 1)


def main(repeats: int = 5) -> int:
    os.chdir(ROOT)
    import rmct

    tmp = Path(tempfile.mkdtemp(prefix="rmct-bench-"))
    cli_s, py_s, proc_s = [], [], []
    script = f"import rmct; rmct.run_study('magnet_count.toml', out={str(tmp / 'proc')!r}, jobs={JOBS})"
    # one warm-up of each (page cache, CPU frequency)
    subprocess.run([str(STUDIES), "run", "magnet_count.toml", "--out", str(tmp / "cli"), "--quiet", "--jobs", JOBS], check=False)
    rmct.run_study("magnet_count.toml", out=tmp / "py", jobs=int(JOBS))
    for _ in range(repeats):
        for d in ("cli", "py", "proc"):
            shutil.rmtree(tmp / d, ignore_errors=True)
        t0 = time.perf_counter()
        r = subprocess.run([str(STUDIES), "run", "magnet_count.toml", "--out", str(tmp / "cli"), "--quiet", "--jobs", JOBS])
        cli_s.append(time.perf_counter() - t0)
        assert r.returncode == 0
        t0 = time.perf_counter()
        rmct.run_study("magnet_count.toml", out=tmp / "py", jobs=int(JOBS))
        py_s.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-c", script], check=True)
        proc_s.append(time.perf_counter() - t0)
        same = (tmp / "cli" / "results.csv").read_bytes() == (tmp / "py" / "results.csv").read_bytes()
        assert same, "results.csv differs between the CLI and Python"
    shutil.rmtree(tmp, ignore_errors=True)
    cli, py, proc = (statistics.median(x) for x in (cli_s, py_s, proc_s))
    print(f"magnet_count, {repeats} runs each, jobs={JOBS}, medians (min):")
    print(f"  CLI  studies run            {cli:7.3f} s  ({min(cli_s):.3f})")
    print(f"  rmct.run_study in-process   {py:7.3f} s  ({min(py_s):.3f})  overhead {100 * (py / cli - 1):+.1f} %")
    print(f"  python -c 'import rmct; …'  {proc:7.3f} s  ({min(proc_s):.3f})  overhead {100 * (proc / cli - 1):+.1f} %")
    return 0


if __name__ == "__main__":
    sys.exit(main(*(int(a) for a in sys.argv[1:])))
