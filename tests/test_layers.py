"""The agents package is layered: its modules' imports (lazy ones too) form no cycle."""

import ast
from pathlib import Path

import agents

PACKAGE = Path(agents.__file__).parent


def _imports(path: Path) -> set[str]:
    """The ``agents.*`` modules a file imports anywhere in it (top level or in a function)."""
    out = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom) and node.module:
            if node.module == "agents":  # from agents import train
                out |= {f"agents.{a.name}" for a in node.names}
            elif node.module.startswith("agents."):
                out.add(node.module)
        elif isinstance(node, ast.Import):
            out |= {a.name for a in node.names if a.name.startswith("agents.")}
    return out


def _graph() -> dict[str, set[str]]:
    mods = {f"agents.{p.stem}": p for p in PACKAGE.glob("*.py") if p.stem != "__init__"}
    return {m: _imports(p) & set(mods) for m, p in mods.items()}


def _cycle(graph: dict[str, set[str]]) -> list[str] | None:
    state: dict[str, int] = {}  # 1 on the path, 2 done
    path: list[str] = []

    def visit(m: str) -> list[str] | None:
        state[m] = 1
        path.append(m)
        for dep in sorted(graph[m]):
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


def test_agents_imports_form_no_cycle():
    graph = _graph()
    assert graph.get("agents.train")  # the graph was read
    cycle = _cycle(graph)
    assert cycle is None, " -> ".join(cycle)


def test_the_cycle_finder_finds_a_cycle():
    assert _cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert _cycle({"a": {"b"}, "b": set()}) is None


def test_commands_sit_above_the_shared_modules():
    # the shared layers never reach up into a command
    commands = {"agents.train", "agents.evaluate", "agents.baseline", "agents.compare"}
    commands |= {"agents.report", "agents.cli", "agents.sweep", "agents.tune", "agents.__main__"}
    commands |= {"agents.tune_families"}  # python -m agents.tune_families (make tune-configs)
    graph = _graph()
    for module, deps in graph.items():
        if module not in commands:
            assert not deps & commands, f"{module} imports {sorted(deps & commands)}"
