"""Every preset under ``conf/`` is mostly settings: comments at most a quarter of its lines.

How lines are counted (issue 19): blank lines are not counted; a *comment line* is a line
whose first non-blank character is ``#``, except Hydra's ``# @package`` directive (a
setting of the file, not prose); every other non-blank line is a setting line, a trailing
``# ...`` after a value included. A file passes when ``4 * comments <= all non-blank
lines``. The long derivations and measurement records live in the docs pages
(``docs/controllers/rhonn.md``, ``docs/controllers/baselines.md``, ``docs/presets.md``).
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
PRESETS = sorted((ROOT / "conf").rglob("*.yaml"))


def comment_share(text: str) -> tuple[int, int]:
    """(comment lines, non-blank lines) of a YAML file, counted as the module says."""
    lines = [line.strip() for line in text.splitlines() if line.strip()]
    comments = [x for x in lines if x.startswith("#") and not x.startswith("# @package")]
    return len(comments), len(lines)


def test_the_count_follows_the_rule():
    text = "# @package _global_\n# what it is\n\nname: x  # trailing\n# a\n#\nkey: 1\n"
    assert comment_share(text) == (3, 6)


def test_there_are_presets():
    assert len(PRESETS) > 40


@pytest.mark.parametrize("path", PRESETS, ids=lambda p: p.relative_to(ROOT / "conf").as_posix())
def test_comments_are_at_most_a_quarter_of_the_lines(path):
    comments, lines = comment_share(path.read_text())
    assert 4 * comments <= lines, (
        f"{path.relative_to(ROOT)}: {comments} comment lines of {lines} non-blank lines "
        f"(at most {lines // 4}): move the derivation to its docs page"
    )


LINK = re.compile(r"(docs/[\w/.-]+\.md)(?:#([\w-]+))?")


def slug(heading: str) -> str:
    """The anchor the docs site gives a heading (Python-Markdown's toc ``slugify``:
    lower case, characters other than word characters, spaces and hyphens dropped,
    spaces to hyphens)."""
    text = re.sub(r"[^\w\s-]", "", heading).strip().lower()
    return re.sub(r"[-\s]+", "-", text)


def test_the_slug_is_the_site_s():
    assert slug("disturbance/heli_gusts") == "disturbanceheli_gusts"
    assert slug("tune (top level)") == "tune-top-level"


@pytest.mark.parametrize(
    "path", sorted((ROOT / "conf" / "controller").glob("*.yaml")), ids=lambda p: p.stem
)
def test_every_controller_preset_points_at_its_docs_page(path):
    assert LINK.search(path.read_text()), f"{path.relative_to(ROOT)}: no link to its docs page"


@pytest.mark.parametrize("path", PRESETS, ids=lambda p: p.relative_to(ROOT / "conf").as_posix())
def test_the_links_of_a_preset_resolve(path):
    for page, anchor in LINK.findall(path.read_text()):
        assert (ROOT / page).is_file(), f"{path.relative_to(ROOT)}: no page {page}"
        if anchor:
            headings = re.findall(r"^#+ (.+)$", (ROOT / page).read_text(), re.M)
            slugs = {slug(h) for h in headings}
            assert anchor in slugs, f"{path.relative_to(ROOT)}: {page} has no heading #{anchor}"


PAGES = ["docs/controllers/rhonn.md", "docs/controllers/baselines.md", "docs/presets.md"]
QUOTE = re.compile(r"^File: `(conf/[^`]+)`\.$.*?^```yaml\n(.*?)^```$", re.S | re.M)


def quotes() -> list[tuple[str, str]]:
    """(conf file, the YAML quoted in its docs section) of every preset section."""
    return [m.groups() for page in PAGES for m in QUOTE.finditer((ROOT / page).read_text())]


def test_every_preset_section_quotes_the_file_s_values():
    found = quotes()
    assert len(found) >= 40
    stale = [f for f, q in found if yaml.safe_load(q) != yaml.safe_load((ROOT / f).read_text())]
    assert not stale, f"the docs quote other values than these files hold: {stale}"


def test_the_quote_check_can_fail():
    (conf, text), *_ = quotes()
    assert yaml.safe_load(text + "\nextra_key: 1\n") != yaml.safe_load((ROOT / conf).read_text())
