"""``python agent/optimise/analytic.py FILE.toml BOWL``: the analytic smoke-test task's evaluation (stdlib only).

Reads the candidate's settings file like a trial would and prints ``{"value": f}`` where f is a
quadratic bowl ``Σ ((v − centre) / width)²`` over ``BOWL`` = ``sec.key=centre:width;...``.
``--crash-above sec.key=V`` aborts and ``--hang-above sec.key=V`` hangs when that value is above
V, so that tests can check penalties and timeouts with real failing processes.
"""

from __future__ import annotations

import argparse
import json
import os
import time
import tomllib


def _bound(text: str) -> tuple[str, float]:
    name, _, v = text.partition("=")
    return name, float(v)


def main() -> int:
    """Evaluate the bowl for the file's values; print one JSON line."""
    ap = argparse.ArgumentParser(prog="python -m agent.optimise.analytic")
    ap.add_argument("config")
    ap.add_argument("bowl")
    ap.add_argument("--crash-above", type=_bound)
    ap.add_argument("--hang-above", type=_bound)
    args = ap.parse_args()
    with open(args.config, "rb") as f:
        data = tomllib.load(f)

    def value(name: str) -> float:
        section, _, key = name.partition(".")
        return float(data[section][key])

    if args.crash_above and value(args.crash_above[0]) > args.crash_above[1]:
        os.abort()
    if args.hang_above and value(args.hang_above[0]) > args.hang_above[1]:
        time.sleep(3600)
    total = 0.0
    for term in args.bowl.split(";"):
        name, _, cw = term.partition("=")
        centre, _, width = cw.partition(":")
        total += ((value(name) - float(centre)) / float(width)) ** 2
    print(json.dumps({"value": total}))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
