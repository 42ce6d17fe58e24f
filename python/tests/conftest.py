"""Shared fixtures: the repository, the CLI binary to compare with, the reference mission."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import pytest

import lvs

ROOT = Path(__file__).resolve().parents[2]
MISSION = ROOT / "missions" / "minotaur1_sso.toml"


@pytest.fixture(scope="session")
def lvs_cli() -> Path:
    """The `lvs` binary the Rust tests built (scripts/test.sh sets LVS_BIN)."""
    candidates = [os.environ.get("LVS_BIN", ""), ROOT / "target" / "debug" / "lvs"]
    for c in candidates:
        if c and Path(c).is_file():
            return Path(c)
    raise RuntimeError("no lvs binary: run `cargo build --bin lvs` or set LVS_BIN")


@pytest.fixture(scope="session")
def mission() -> lvs.Mission:
    """The committed Minotaur-I mission file (the same text as the embedded default)."""
    return lvs.Mission.load(MISSION)


def run_cli(binary: Path, *args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    """Runs the CLI, failing the test with its stderr when it fails."""
    out = subprocess.run([str(binary), *args], cwd=cwd, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    return out
