"""MkDocs hooks: pages whose text is written once, elsewhere in the repository.

Two markers in a page's Markdown are replaced before it is rendered:

- ``<!-- include README.md -->``: the README, with its links into ``docs/`` made relative to
  the site (``docs/physics.md`` -> ``physics.md``), so the README is the home page and its
  numbers exist once.
- ``<!-- docstring PATH OBJECT "SECTION" -->``: the body of the ``## SECTION`` part (the first
  heading that starts with SECTION) of OBJECT's docstring in the source file PATH, read with
  :mod:`ast` (nothing is imported). The version history is kept this way only in the
  ``SnakeEnv`` docstring.

A marker whose file, object or section does not exist fails the build.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

from mkdocs.exceptions import PluginError

ROOT = Path(__file__).resolve().parent.parent
README_MARKER = "<!-- include README.md -->"
DOCSTRING_MARKER = re.compile(r'<!-- docstring (?P<path>\S+) (?P<obj>\S+) "(?P<section>[^"]+)" -->')
#: A Markdown link or image target that starts in ``docs/`` (README-relative).
DOCS_LINK = re.compile(r"\]\(docs/")


def docstring_section(path: str, obj: str, section: str) -> str:
    """The body of one ``## section`` of a class's or function's docstring.

    Args:
        path: Source file, relative to the repository root.
        obj: Name of a top-level class or function in it.
        section: The start of the section's heading (after ``## ``).

    Returns:
        The section's lines up to the next ``## `` heading, without its heading.

    Raises:
        PluginError: The file, the object, its docstring or the section is missing.
    """
    source = ROOT / path
    if not source.is_file():
        raise PluginError(f"docstring marker: no file {path}")
    tree = ast.parse(source.read_text(encoding="utf-8"))
    nodes = [
        n
        for n in tree.body
        if isinstance(n, ast.ClassDef | ast.FunctionDef | ast.AsyncFunctionDef) and n.name == obj
    ]
    doc = ast.get_docstring(nodes[0]) if nodes else None
    if not doc:
        raise PluginError(f"docstring marker: no docstring of {obj} in {path}")
    lines = doc.splitlines()
    starts = [i for i, line in enumerate(lines) if line.startswith(f"## {section}")]
    if not starts:
        raise PluginError(f"docstring marker: no section '## {section}' in {obj} ({path})")
    body = []
    for line in lines[starts[0] + 1 :]:
        if line.startswith("## "):
            break
        body.append(line)
    return "\n".join(body).strip("\n") + "\n"


def readme_for_site() -> str:
    """The README with its ``docs/...`` links made relative to the docs folder."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    return DOCS_LINK.sub("](", text)


def on_page_markdown(markdown: str, **kwargs: object) -> str:
    """Replace the markers of a page (MkDocs ``on_page_markdown`` event)."""
    if README_MARKER in markdown:
        markdown = markdown.replace(README_MARKER, readme_for_site())
    return DOCSTRING_MARKER.sub(
        lambda m: docstring_section(m["path"], m["obj"], m["section"]), markdown
    )
