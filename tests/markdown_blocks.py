"""The ```python blocks of a docs page, run in order in one namespace (the page's example)."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
_BLOCK = re.compile(r"^```python\n(.*?)^```", re.S | re.M)


def python_blocks(page: str) -> list[str]:
    """The code of every ```python block of ``docs/<page>``, in order."""
    return _BLOCK.findall((ROOT / "docs" / page).read_text())


def run_page(page: str) -> dict:
    """Run the page's python blocks one after the other; return their namespace."""
    namespace: dict = {"__name__": f"docs.{page}"}
    blocks = python_blocks(page)
    assert blocks, f"docs/{page} has no python block"
    for i, code in enumerate(blocks):
        exec(compile(code, f"docs/{page} (python block {i + 1})", "exec"), namespace)
    return namespace
