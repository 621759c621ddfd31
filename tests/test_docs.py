"""The README is a guide: short, the three first steps in its first screen, no dead links.

The docs site itself is checked by ``make docs`` (``mkdocs build --strict``, run by CI after
``make test``): its links, anchors and API references. These tests need no MkDocs.
"""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
README = ROOT / "README.md"
#: Markdown links and images: ``[text](target)`` / ``![alt](target)``.
LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)\)")
FIRST_SCREEN = 50  # lines


def _readme() -> str:
    return README.read_text(encoding="utf-8")


def _slug(heading: str) -> str:
    """The anchor of a heading, as MkDocs' toc and GitHub make it (for plain headings)."""
    text = re.sub(r"[^\w\- ]", "", heading.strip().lower())
    return re.sub(r"\s+", "-", text)


def _anchors(markdown_file: Path) -> set[str]:
    text = markdown_file.read_text(encoding="utf-8")
    text = re.sub(r"```.*?```", "", text, flags=re.S)  # a '# comment' in code is no heading
    return {_slug(m[1]) for m in re.finditer(r"^#+ (.+)$", text, flags=re.M)}


def test_readme_is_at_most_250_lines():
    assert len(_readme().splitlines()) <= 250


def test_first_screen_reaches_make_train_gym_make_and_snake_evaluate():
    first = "\n".join(_readme().splitlines()[:FIRST_SCREEN])
    for needle in ("make train", 'gym.make("snake_env:', "snake evaluate"):
        assert needle in first, f"{needle!r} is not in the README's first {FIRST_SCREEN} lines"


def test_readme_says_a_run_folder_is_code():
    text = _readme()
    assert "A run folder is code" in text
    assert "pickle" in text


def test_every_relative_link_in_readme_resolves():
    targets = [t for t in LINK.findall(_readme()) if not re.match(r"[a-z]+:", t)]
    assert targets, "no links found: the pattern is wrong"
    for target in targets:
        path, _, anchor = target.partition("#")
        file = (README.parent / path).resolve() if path else README
        assert file.exists(), f"README links to {target}, which does not exist"
        if anchor and file.suffix == ".md":
            assert anchor in _anchors(file), f"README links to {target}: no such heading"


def test_readme_carries_no_copy_of_the_version_history():
    # The history is the SnakeEnv docstring's section, shown on docs/version-history.md.
    text = _readme()
    for entry in ("v1 (2026-12-15)", "v2 (2026-12-16)", "v3 (2026-12-16)"):
        assert entry not in text
    marker = '<!-- docstring snake_env/env.py SnakeEnv "Version history" -->'
    assert marker in (ROOT / "docs" / "version-history.md").read_text(encoding="utf-8")
    assert "## Version history" in (ROOT / "snake_env" / "env.py").read_text(encoding="utf-8")
