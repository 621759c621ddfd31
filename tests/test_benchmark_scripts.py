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


def test_experiment_configs_match_their_template(monkeypatch):
    """``make results`` starts with ``experiments.py configs --check``: the committed files
    must be what the template (the default config's PPO section) gives."""
    monkeypatch.syspath_prepend(str(BENCHMARKS))
    path = BENCHMARKS / "experiments.py"
    spec = importlib.util.spec_from_file_location("_bench_experiments_check", path)
    module = importlib.util.module_from_spec(spec)
    monkeypatch.setitem(sys.modules, spec.name, module)
    spec.loader.exec_module(module)
    assert module.main(["configs", "--check"]) == 0
