"""Every benchmark script imports (a moved name broke ``make results`` once, unnoticed)."""

import importlib.util
import sys
from pathlib import Path

import pytest

BENCHMARKS = Path(__file__).resolve().parents[1] / "benchmarks"


@pytest.mark.parametrize("path", sorted(BENCHMARKS.glob("*.py")), ids=lambda p: p.name)
def test_benchmark_script_imports(path, monkeypatch):
    monkeypatch.syspath_prepend(str(BENCHMARKS))  # the scripts import their siblings
    spec = importlib.util.spec_from_file_location(f"_bench_{path.stem}", path)
    module = importlib.util.module_from_spec(spec)
    monkeypatch.setitem(sys.modules, spec.name, module)
    spec.loader.exec_module(module)  # runs the imports and definitions, not main()
    assert callable(getattr(module, "main", None))


def test_the_report_package_runs_as_a_command(tmp_path):
    """``make results`` ends with ``python -m benchmarks.report all``: it must run here too."""
    from benchmarks.report.__main__ import main

    out = tmp_path / "RESULTS.md"
    assert main(["write", "--out", str(out), "--figures", str(tmp_path)]) == 0
    text = out.read_text(encoding="utf-8")
    assert text.startswith("# Results") and "## 9. Runs" in text and "### SnakePath" in text
