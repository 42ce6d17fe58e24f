"""The type stubs match the compiled module (mypy's stubtest) and the package is typed."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import lvs


def test_the_stubs_match_the_compiled_module():
    out = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "lvs._lvs"],
        capture_output=True,
        text=True,
    )
    assert out.returncode == 0, out.stdout + out.stderr


def test_the_package_type_checks_with_its_stubs():
    out = subprocess.run(
        [sys.executable, "-m", "mypy", "-p", "lvs"], capture_output=True, text=True
    )
    assert out.returncode == 0, out.stdout + out.stderr


def test_the_package_ships_its_stubs_and_marker():
    folder = Path(lvs.__file__).parent
    assert (folder / "py.typed").is_file()
    assert (folder / "_lvs.pyi").is_file()
