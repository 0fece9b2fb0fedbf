"""``python -m studies``: run every study (or those named), then say how long each took."""

from __future__ import annotations

import argparse
import importlib
import sys
import time

from studies import STUDIES


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument(
        "names", nargs="*", help=f"studies to run (default all: {', '.join(STUDIES)})"
    )
    args = parser.parse_args(argv)
    unknown = [n for n in args.names if n not in STUDIES]
    if unknown:
        print(f"error: unknown study {unknown[0]!r}; known: {', '.join(STUDIES)}", file=sys.stderr)
        return 2
    total = time.perf_counter()
    for name in args.names or list(STUDIES):
        start = time.perf_counter()
        status = importlib.import_module(STUDIES[name]).main()
        print(f"{name}: {time.perf_counter() - start:.1f} s")
        if status:
            return status
    print(f"all studies: {time.perf_counter() - total:.1f} s; now python studies/render.py")
    return 0


if __name__ == "__main__":
    sys.exit(main())
