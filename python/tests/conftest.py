"""Shared fixtures: the repository root as working directory (studies/ and geometry/ resolve
as for the command line) and the `studies` binary of the same build, to compare against."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(autouse=True)
def at_root(monkeypatch):
    monkeypatch.chdir(ROOT)


@pytest.fixture(scope="session")
def studies() -> Path:
    """The `studies` command line (RMCT_STUDIES, else target/release/studies, built if
    missing)."""
    exe = Path(os.environ.get("RMCT_STUDIES", ROOT / "target" / "release" / "studies"))
    if not exe.is_file():
        subprocess.run(
            ["cargo", "build", "--release", "--bin", "studies"], cwd=ROOT, check=True
        )
    return exe


def cli(studies: Path, *args: str, check: bool = True) -> subprocess.CompletedProcess:
    """Runs `studies ARGS...` at the repository root."""
    return subprocess.run(
        [str(studies), *args], cwd=ROOT, capture_output=True, text=True, check=check
    )
