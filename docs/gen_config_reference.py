"""Write ``docs/reference/config.md``: every config group and key from the structured schemas.

Walks :class:`rhonn_mj.config.Config` (every group and nested dataclass), the schema of
every controller kind (``rhonn_mj.control.registry.CONTROLLERS``, each ``cls.Config``)
and the options of every group in ``conf/`` (the first comment line of each YAML file).
A key's doc is the comment on its line in the dataclass source, else the comment block
above the run of fields it belongs to, else the first sentence of the class docstring
that names it in double backticks; a key with none of them says so.

    python docs/gen_config_reference.py            # (re)write the page
    python docs/gen_config_reference.py --check    # exit 1 if the page is stale (CI)
"""

from __future__ import annotations

import argparse
import dataclasses
import inspect
import io
import re
import sys
import tokenize
import typing
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "docs" / "reference" / "config.md"
CONF = ROOT / "conf"


def _field_comments(cls: type) -> dict[str, str]:
    """Comments on the lines of a dataclass's fields (``name: T = v  # comment``); a
    comment continued on the following comment-only lines is joined."""
    try:
        source = inspect.getsource(cls)
    except (OSError, TypeError):
        return {}
    out: dict[str, str] = {}
    lines = source.splitlines()
    field_re = re.compile(r"^\s{4}([a-z_][a-z0-9_]*)\s*:")
    tokens = list(tokenize.generate_tokens(io.StringIO(source).readline))
    comment_at = {
        t.start[0]: t.string.lstrip("#").strip() for t in tokens if t.type == tokenize.COMMENT
    }
    above: str | None = None  # a comment block above a run of fields describes each of them
    for number, line in enumerate(lines, start=1):
        stripped = line.strip()
        if stripped.startswith("#"):
            prev = lines[number - 2].strip() if number > 1 else ""
            block = above if prev.startswith("#") and above is not None else ""
            above = (block + " " + comment_at.get(number, "")).strip()
            continue
        match = field_re.match(line)
        if not match:
            above = None
            continue
        if number not in comment_at:
            if above:
                out[match.group(1)] = above
            continue
        text = [comment_at[number]]
        nxt = number + 1
        while nxt <= len(lines) and lines[nxt - 1].strip().startswith("#"):
            text.append(comment_at.get(nxt, ""))
            nxt += 1
        out[match.group(1)] = " ".join(t for t in text if t)
    return out


def _docstring_mentions(cls: type) -> dict[str, str]:
    """The first sentence of the class docstring (or of a base's) naming ``key``."""
    out: dict[str, str] = {}
    for klass in reversed(cls.__mro__):
        doc = inspect.cleandoc(klass.__dict__.get("__doc__") or "")
        sentences = re.split(
            r"(?<!e\.g\.)(?<!i\.e\.)(?<=[.;:])\s+(?=[A-Z`(])", " ".join(doc.split())
        )
        for sentence in sentences:
            for span in re.findall(r"``(.+?)``", sentence):
                for key in re.findall(r"[A-Za-z_][A-Za-z0-9_]*", span):
                    out.setdefault(key, sentence)
    return out


def _type_name(tp: typing.Any) -> str:
    if isinstance(tp, str):
        return tp
    if isinstance(tp, type) and not typing.get_args(tp):
        return tp.__name__
    return str(tp).replace("typing.", "")


def _default(f: dataclasses.Field) -> str:
    if f.default is not dataclasses.MISSING:
        value = f.default
    elif f.default_factory is not dataclasses.MISSING:  # type: ignore[misc]
        value = f.default_factory()  # type: ignore[misc]
    else:
        return "(required)"
    if dataclasses.is_dataclass(value):
        return f"({type(value).__name__})"
    if value == "???":
        return "??? (mandatory)"
    return repr(value)


def _cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def _walk(cls: type, prefix: str, rows: list[tuple[str, str, str, str]]) -> None:
    hints = typing.get_type_hints(cls)
    comments = _field_comments(cls)
    mentions = _docstring_mentions(cls)
    for f in dataclasses.fields(cls):
        key = f"{prefix}{f.name}"
        tp = hints.get(f.name, f.type)
        nested = None
        if f.default_factory is not dataclasses.MISSING:  # type: ignore[misc]
            probe = f.default_factory()  # type: ignore[misc]
            if dataclasses.is_dataclass(probe):
                nested = type(probe)
        doc = comments.get(f.name) or mentions.get(f.name)
        if nested is not None and not doc:
            doc = f"the group below ({_summary(nested)})"
        doc = doc or "(no doc in the schema)"
        rows.append((key, _type_name(tp), _default(f), doc))
        if nested is not None and f.name != "controller":
            _walk(nested, key + ".", rows)


def _table(rows: list[tuple[str, str, str, str]]) -> list[str]:
    out = ["| key | type | default | doc |", "|---|---|---|---|"]
    for key, tp, default, doc in rows:
        out.append(f"| `{key}` | `{_cell(tp)}` | `{_cell(default)}` | {_cell(doc)} |")
    return out


def _summary(cls: type) -> str:
    doc = inspect.cleandoc(cls.__doc__ or "")
    return " ".join(doc.split("\n\n")[0].split())


def _options(group_dir: Path) -> list[str]:
    out = ["| option | what it is (its first comment line) |", "|---|---|"]
    for path in sorted(group_dir.glob("*.yaml")):
        first = ""
        for line in path.read_text().splitlines():
            stripped = line.strip()
            if stripped.startswith("#") and not stripped.startswith("# @package"):
                first = stripped.lstrip("#").strip()
                break
        out.append(f"| `{path.stem}` | {_cell(first) or '(no comment)'} |")
    return out


def render() -> str:
    from rhonn_mj.config import Config
    from rhonn_mj.control.registry import CONTROLLERS

    lines = [
        "# Configuration reference",
        "",
        "<!-- generated by docs/gen_config_reference.py from the structured schemas; "
        "do not edit by hand -->",
        "",
        "Generated from the code by `python docs/gen_config_reference.py` (CI runs it with "
        "`--check`). Every key of `rhonn_mj.config.Config`, of every controller kind's "
        "schema, and the options of every group in `conf/`. A key is set on the command "
        "line as `group.key=value` (`python experiments/run.py sim.duration=5`); an option "
        "of a group is chosen as `group=option` (`sensor=encoder`).",
        "",
        "## Run config (`rhonn_mj.config.Config`)",
        "",
    ]
    top: list[tuple[str, str, str, str]] = []
    hints = typing.get_type_hints(Config)
    comments = _field_comments(Config)
    for f in dataclasses.fields(Config):
        probe = f.default_factory() if f.default_factory is not dataclasses.MISSING else None  # type: ignore[misc]
        if f.name == "controller":
            continue
        if dataclasses.is_dataclass(probe):
            rows: list[tuple[str, str, str, str]] = []
            _walk(type(probe), f"{f.name}.", rows)
            lines += [
                f"### `{f.name}` ({type(probe).__name__})",
                "",
                _summary(type(probe)),
                "",
                *_table(rows),
                "",
            ]
        else:
            doc = comments.get(f.name) or "(no doc in the schema)"
            top.append((f.name, _type_name(hints.get(f.name, f.type)), _default(f), doc))
    lines += ["### Top-level keys", "", *_table(top), ""]
    lines += [
        "## Controllers (`controller.*`, one schema per kind)",
        "",
        "The `controller` node takes the schema of the kind its preset extends "
        "(`defaults: [<kind>_schema, _self_]`); the registry is "
        "`rhonn_mj.control.registry.CONTROLLERS`.",
        "",
    ]
    for kind, cls in CONTROLLERS.items():
        rows = []
        _walk(cls.Config, "controller.", rows)
        lines += [
            f"### `{kind}` ({cls.Config.__name__}, class `{cls.__name__}`)",
            "",
            _summary(cls.Config),
            "",
            *_table(rows),
            "",
        ]
    lines += ["## Config groups and their options (`conf/`)", ""]
    for group_dir in sorted(p for p in CONF.rglob("*") if p.is_dir()):
        if not any(group_dir.glob("*.yaml")):
            continue
        group = group_dir.relative_to(CONF).as_posix()
        lines += [f"### `{group}`", "", *_options(group_dir), ""]
    lines += ["### Primary configs", "", *_options(CONF), ""]
    return "\n".join(lines).rstrip() + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="fail if the page is stale")
    args = parser.parse_args(argv)
    text = render()
    if args.check:
        if not OUT.exists() or OUT.read_text() != text:
            print(
                f"error: {OUT.relative_to(ROOT)} is stale; run python docs/gen_config_reference.py",
                file=sys.stderr,
            )
            return 1
        return 0
    OUT.parent.mkdir(parents=True, exist_ok=True)
    tmp = OUT.with_suffix(".md.tmp")
    tmp.write_text(text)
    tmp.replace(OUT)
    print(f"wrote {OUT.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
