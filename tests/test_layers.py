"""The tree is layered: snake_env below agents and benchmarks, and no import cycle anywhere.

The imports are read from the source (``ast``), lazy ones inside functions too, so a cycle that
only closes when a function runs is found as well. ``if TYPE_CHECKING:`` blocks are skipped
(they never run). An import is resolved the way Python would find it: ``import a.b`` and
``from a import b`` (``a.b`` when that is a module of the tree, else ``a``), relative imports,
and a script's sibling imports (``from physics_convergence import ROOT`` in a file whose
folder holds ``physics_convergence.py``, found through ``sys.path[0]`` or ``sys.path.insert``).
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
#: The packages of the tree, lowest layer first.
PACKAGES = ("snake_env", "agents", "benchmarks")


#: The one cycle benchmarks/ has today; issue 32 item 3 (benchmarks as a package) removes it.
def _module_name(path: Path, root: Path) -> str:
    parts = list(path.relative_to(root).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _modules(root: Path, packages: tuple[str, ...]) -> dict[str, Path]:
    """Every module of the packages under ``root``: dotted name -> file."""
    out = {}
    for package in packages:
        for path in sorted((root / package).rglob("*.py")):
            out[_module_name(path, root)] = path
    return out


def _is_type_checking(node: ast.If) -> bool:
    test = node.test
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING"
    )


def _import_nodes(tree: ast.AST) -> list[ast.Import | ast.ImportFrom]:
    """The import statements of a module, anywhere in it but under ``if TYPE_CHECKING:``."""
    out: list[ast.Import | ast.ImportFrom] = []
    stack = [tree]
    while stack:
        node = stack.pop()
        if isinstance(node, ast.Import | ast.ImportFrom):
            out.append(node)
        children = list(ast.iter_child_nodes(node))
        if isinstance(node, ast.If) and _is_type_checking(node):
            children = node.orelse
        stack.extend(children)
    return out


def _imports(module: str, path: Path, known: set[str]) -> set[str]:
    """The modules of the tree that ``module`` (the file ``path``) imports."""
    is_package = path.name == "__init__.py"
    package = module if is_package else module.rpartition(".")[0]
    siblings = {m.rpartition(".")[2]: m for m in known if m.rpartition(".")[0] == package}
    tops = {m.partition(".")[0] for m in known}

    def absolute(name: str) -> str | None:
        """``name`` as a module of the tree: itself, or a script's sibling."""
        top = name.partition(".")[0]
        if top not in tops and top in siblings:  # a sibling script, through sys.path[0]
            name = f"{package}.{name}"
        while name and name not in known:  # a.b.attr -> a.b
            name = name.rpartition(".")[0]
        return name or None

    out = set()
    for node in _import_nodes(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        else:
            base = node.module or ""
            if node.level:
                anchor = package.split(".")
                anchor = anchor[: len(anchor) - (node.level - 1)]
                base = ".".join([*anchor, base] if base else anchor)
            # from a import b: the module a.b when there is one, else a
            targets = [f"{base}.{a.name}" if base else a.name for a in node.names]
        for target in targets:
            found = absolute(target)
            if found is not None and found != module:
                out.add(found)
    return out


def _graph(
    packages: tuple[str, ...] = PACKAGES, root: Path = ROOT, tree: tuple[str, ...] = PACKAGES
) -> dict[str, set[str]]:
    """Module -> the modules of ``tree`` it imports, for the modules of ``packages``."""
    mods = _modules(root, tree)
    known = set(mods)
    return {m: _imports(m, p, known) for m, p in mods.items() if m.partition(".")[0] in packages}


def _cycle(graph: dict[str, set[str]]) -> list[str] | None:
    state: dict[str, int] = {}  # 1 on the path, 2 done
    path: list[str] = []

    def visit(m: str) -> list[str] | None:
        state[m] = 1
        path.append(m)
        for dep in sorted(graph.get(m, ())):
            if state.get(dep) == 1:
                return [*path[path.index(dep) :], dep]
            if dep not in state and (found := visit(dep)):
                return found
        path.pop()
        state[m] = 2
        return None

    for m in sorted(graph):
        if m not in state and (found := visit(m)):
            return found
    return None


def test_the_cycle_finder_finds_a_cycle():
    assert _cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert _cycle({"a": {"b"}, "b": set()}) is None


def test_imports_are_resolved_like_python_does(tmp_path):
    files = {
        "pkg/__init__.py": "from pkg import a\n",
        "pkg/a.py": "import pkg.b\nfrom . import c\nfrom .d import thing\n",
        "pkg/b.py": "def f():\n    from pkg.c import g\n",
        "pkg/c.py": "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    import pkg.a\n",
        "pkg/d.py": "from e import x  # a sibling script\nimport os\n",
        "pkg/e.py": "",
    }
    for rel, text in files.items():
        (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / rel).write_text(text)
    graph = _graph(("pkg",), tmp_path, ("pkg",))
    assert graph == {
        "pkg": {"pkg.a"},
        "pkg.a": {"pkg.b", "pkg.c", "pkg.d"},
        "pkg.b": {"pkg.c"},
        "pkg.c": set(),  # the TYPE_CHECKING import never runs
        "pkg.d": {"pkg.e"},
        "pkg.e": set(),
    }


def test_the_graph_reads_every_package():
    graph = _graph()
    assert graph["agents.train"] and graph["snake_env.env"]  # imports were read
    assert "snake_env.metrics" in graph["agents.callbacks"]  # across packages
    assert {m.partition(".")[0] for m in graph} == set(PACKAGES)


def test_snake_env_imports_nothing_from_agents_or_benchmarks():
    for module, deps in _graph(("snake_env",)).items():
        above = sorted(d for d in deps if not d.startswith("snake_env"))
        assert not above, f"{module} imports {above}"


def test_importing_and_running_snake_env_loads_no_agents_or_benchmarks():
    # the dynamic check besides the static one: what is in sys.modules after a step
    code = (
        "import sys, gymnasium as gym, snake_env\n"
        "env = gym.make('snake_env:SnakeForward-v7')\n"
        "env.reset(seed=0)\n"
        "env.step(env.action_space.sample())\n"
        "print(sorted(m for m in sys.modules if m.split('.')[0] in ('agents', 'benchmarks')))\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True
    )
    assert out.stdout.strip() == "[]", out.stdout


def test_snake_env_and_agents_form_no_import_cycle():
    cycle = _cycle(_graph(("snake_env", "agents")))
    assert cycle is None, " -> ".join(cycle)


def test_the_whole_tree_forms_no_import_cycle():
    cycle = _cycle(_graph())
    assert cycle is None, " -> ".join(cycle)


def test_commands_sit_above_the_shared_modules():
    # the shared layers of agents never reach up into a command
    commands = {"agents.train", "agents.evaluate", "agents.baseline", "agents.compare"}
    commands |= {"agents.report", "agents.cli", "agents.sweep", "agents.tune", "agents.__main__"}
    commands |= {"agents.tune_families"}  # python -m agents.tune_families (make tune-configs)
    for module, deps in _graph(("agents",)).items():
        if module not in commands:
            assert not deps & commands, f"{module} imports {sorted(deps & commands)}"
