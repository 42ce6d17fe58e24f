"""Shared fixtures: the repository, the CLI binary to compare with, the reference mission."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path
from typing import Mapping

import pytest

import lvs

ROOT = Path(__file__).resolve().parents[2]
MISSION = ROOT / "missions" / "minotaur1_sso.toml"


def cargo_target_dir(env: Mapping[str, str] | None = None) -> Path:
    """Cargo's target folder: `CARGO_TARGET_DIR` when set (relative to the repository, as
    cargo takes it), else `target/` in the repository."""
    env = os.environ if env is None else env
    d = env.get("CARGO_TARGET_DIR", "")
    return (ROOT / d).resolve() if d else ROOT / "target"


def find_cli(env: Mapping[str, str] | None = None) -> Path:
    """The `lvs` binary the Rust tests built: `LVS_BIN` (scripts/test.sh sets it), else the
    debug binary in cargo's target folder."""
    env = os.environ if env is None else env
    candidates = [env.get("LVS_BIN", ""), str(cargo_target_dir(env) / "debug" / "lvs")]
    for c in candidates:
        if c and Path(c).is_file():
            return Path(c)
    raise RuntimeError(
        f"no lvs binary in {candidates}: run `cargo build --bin lvs` or set LVS_BIN"
    )


@pytest.fixture(scope="session")
def lvs_cli() -> Path:
    """The `lvs` binary the Rust tests built."""
    return find_cli()


@pytest.fixture(scope="session")
def mission() -> lvs.Mission:
    """The committed Minotaur-I mission file (the same text as the embedded default)."""
    return lvs.Mission.load(MISSION)


def run_cli(binary: Path, *args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    """Runs the CLI, failing the test with its stderr when it fails."""
    out = subprocess.run([str(binary), *args], cwd=cwd, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    return out
