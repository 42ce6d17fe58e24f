"""The README's Python example runs as written."""

from __future__ import annotations

import re

from conftest import ROOT


def test_the_readme_python_example_runs():
    text = (ROOT / "README.md").read_text()
    section = text[text.index("## Python") :]
    code = re.search(r"```python\n(.*?)```", section, re.S)
    assert code is not None
    namespace: dict[str, object] = {}
    exec(compile(code.group(1), "README.md", "exec"), namespace)
    flight = namespace["flight"]
    assert flight.status == "orbit"  # type: ignore[attr-defined]
