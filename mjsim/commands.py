"""The agents' command frames: the usual frame of flat commands ``(name [arg])`` split and sorted
into hinge velocities, other commands and ``(syn)`` without building S-expressions."""

from __future__ import annotations

import math
import re

from mjsim.sexp import atof

#: Frames made only of flat commands ``(name [arg])`` (the usual per-cycle agent message)
#: take a fast path: every parenthesis pair matched by _FLAT_CMD (so there is no nesting).
#: Measured on 22 hinges + syn (issue #11): it saves 62 % of the general path (parse and
#: per-command dispatch); its str split of the canonical "(a 1)(b 2)" saves 25 % of the regex.
_FLAT_CMD = re.compile(r"\(([^()\s]+)(?:[ \t]+([^()\s]+))?[ \t]*\)")


Flat = tuple[list[tuple[int, float]], list[tuple[str, str]], bool]


def flat_commands(text: str, index: dict[str, int]) -> Flat | None:
    """A frame of flat commands: (hinge commands as (joint index, finite value), the other
    commands as (name, argument or ""), whether (syn) was among them), or None for anything
    else (nested or malformed expressions). The commands are those of ``_FLAT_CMD.findall``
    when it matches every parenthesis; ``index`` maps effector names to joint indices."""
    n = text.count("(")
    if n != text.count(")"):
        return None
    if text.isprintable() and text[:1] == "(" and text[-1:] == ")":
        # the canonical form "(a 1)(b 2)(syn)": split it (a printable text has no
        # whitespace but plain spaces; a single one between name and argument)
        pieces = text[1:-1].split(")(")
        if len(pieces) == n:
            cmds = []
            for piece in pieces:
                name, sep, arg = piece.partition(" ")
                if not name or " " in arg or (sep and not arg):
                    break
                cmds.append((name, arg))
            else:
                return sort_flat(cmds, index)
    cmds = _FLAT_CMD.findall(text)
    return sort_flat(cmds, index) if len(cmds) == n else None


def sort_flat(cmds: list[tuple[str, str]], index: dict[str, int]) -> Flat:
    isfinite = math.isfinite
    vels: list[tuple[int, float]] = []
    others: list[tuple[str, str]] = []
    syn = False
    for name, arg in cmds:
        i = index.get(name) if arg else None
        if i is not None:
            try:
                v = float(arg)
            except ValueError:
                v = atof(arg)
            if isfinite(v):
                vels.append((i, v))
        elif name == "syn":
            syn = True
        else:
            others.append((name, arg))
    return vels, others, syn
