"""No decimal number typed by hand in README.md and the docs pages, outside rendered blocks.

A number the docs show comes from a study and is rendered into a block between
``<!-- results:NAME -->`` and ``<!-- /results -->`` (``studies/render.py``). This check
finds decimal numbers (``2.67``, ``0.5``, ``1e-9``, ``8e6``) elsewhere. Not counted,
by rule: fenced code blocks and inline code spans (commands, settings and equations are
written as code: ``controller.gamma2=1e6``, ``x2' = -9.8 sin x1 + 2 u``), HTML comments,
link targets, the pages that programs write (:data:`GENERATED`), and the explicit
:data:`ALLOWED` list (version numbers and the paper's printed constants quoted in prose).

README.md is held to zero. The other pages still hold the numbers of the README's
sections moved there by issue 19 (counted per page by :func:`count`); their total may only
fall (:data:`DOCS_BUDGET`), and the strict target, zero, is an expected failure until
their studies are written.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
#: pages written by programs, not by hand
GENERATED = {
    "docs/reference/config.md",  # docs/gen_config_reference.py
    "docs/comparison/comparison.md",  # experiments/compare.py
}
#: decimal numbers allowed in prose: versions, the paper's printed constants
ALLOWED = {"3.11", "3.12", "3.13", "9.8"}
#: the decimal numbers typed by hand in docs/ (README excluded) when issue 19 moved the
#: README's sections there (python -m pytest tests/test_docs_numbers.py -rx prints it)
DOCS_BUDGET = 617

NUMBER = re.compile(r"(?<![\w.\-/#])-?(?:\d+\.\d+(?:e[-+]?\d+)?|\d+e[-+]?\d+)(?![\w.]*\w)")
BLOCK = re.compile(r"<!-- results:[a-z0-9_]+ -->.*?<!-- /results -->", re.S)
COMMENT = re.compile(r"<!--.*?-->", re.S)
FENCE = re.compile(r"^(```|~~~).*?^\1\s*$", re.S | re.M)
CODE = re.compile(r"(`+)(?!`).+?(?<!`)\1", re.S)
LINK_TARGET = re.compile(r"\]\([^)]*\)")


def hand_typed(text: str) -> list[str]:
    """The decimal numbers of ``text`` outside rendered blocks, code and comments."""
    for pattern in (BLOCK, COMMENT, FENCE, CODE, LINK_TARGET):
        text = pattern.sub(" ", text)
    return [n for n in NUMBER.findall(text) if n.lstrip("-") not in ALLOWED]


def pages() -> list[Path]:
    docs = sorted((ROOT / "docs").rglob("*.md"))
    return [p for p in docs if p.relative_to(ROOT).as_posix() not in GENERATED]


def count() -> dict[str, int]:
    out = {}
    for path in pages():
        n = len(hand_typed(path.read_text()))
        if n:
            out[path.relative_to(ROOT).as_posix()] = n
    return out


def test_the_checker_finds_numbers_and_skips_code_and_blocks():
    text = (
        "RMS 2.67 mrad, 1e-9 and 8e6; issue 19; `gamma2=1e6`; 0.5 s\n"
        "```bash\npython run.py sim.duration=2.5\n```\n"
        "<!-- results:arm_table -->\n| 2.74 |\n<!-- /results -->\n"
        "Python 3.11, g = 9.8; [x](a/b1.2.md) v1.2.3 2.67.\n"
    )
    assert hand_typed(text) == ["2.67", "1e-9", "8e6", "0.5", "2.67"]


def test_no_hand_typed_decimal_in_the_readme():
    found = hand_typed((ROOT / "README.md").read_text())
    assert not found, f"README.md: decimal numbers typed by hand outside rendered blocks: {found}"


def test_the_docs_hold_no_more_hand_typed_numbers_than_before():
    counts = count()
    total = sum(counts.values())
    assert total <= DOCS_BUDGET, (
        f"{total} hand-typed decimal numbers in docs/ (budget {DOCS_BUDGET}): "
        f"render new numbers from a study instead; per page: {counts}"
    )


@pytest.mark.xfail(strict=False, reason="the moved README sections still hold typed numbers")
def test_no_hand_typed_decimal_in_the_docs():
    counts = count()
    assert not counts, f"{sum(counts.values())} hand-typed decimal numbers: {counts}"


def test_the_readme_is_short_and_its_links_resolve():
    text = (ROOT / "README.md").read_text()
    assert len(text.splitlines()) <= 200
    targets = re.findall(r"\]\(([^)#]+)(?:#[^)]*)?\)", text)
    missing = [t for t in targets if "://" not in t and not (ROOT / t).exists()]
    assert targets and not missing, missing
