"""``python -m agent.optimise.with_server -- CMD...``: run a trial against a fresh local rcssserver3d.

Starts the project's ``LocalRcssServer`` (``agent.comm.rcss_local``; sync mode, free ports), runs
``CMD`` with
``--server HOST:PORT --monitor-port M`` appended, passes its output and exit status through and
stops the server, so that every evaluation of ``nao3d optimize --server rcssserver3d`` has its
own server, as each embedded evaluation has its own mjsim. Without an installed rcssserver3d,
``--server rcssserver3d`` is refused before a run starts. ``NAO3D_RCSS_STARTER=module:Class``
names another starter with the same interface (a test's stand-in).
"""

from __future__ import annotations

import importlib
import importlib.util
import os
import subprocess
import sys
from typing import Any

from agent.comm.rcss_local import find_rcssserver3d

STARTER = "agent.comm.rcss_local:LocalRcssServer"
STARTER_ENV = "NAO3D_RCSS_STARTER"


def _found(module: str) -> bool:
    try:
        return importlib.util.find_spec(module) is not None
    except (ModuleNotFoundError, ValueError):
        return False


def _starter_name() -> tuple[str, str]:
    """(module, class) of the starter: ``NAO3D_RCSS_STARTER``, else the project's."""
    module, _, attr = (os.environ.get(STARTER_ENV) or STARTER).partition(":")
    return module, attr or "LocalRcssServer"


def rcss_available() -> bool:
    """Whether a local rcssserver3d can be started (a stand-in starter, or an installed server)."""
    if os.environ.get(STARTER_ENV):
        return _found(_starter_name()[0])
    return find_rcssserver3d().path is not None


def rcss_starter() -> Any:
    """The starter class (``Starter(sync=True).start()`` → host, agent_port, monitor_port, ``stop()``)."""
    module, attr = _starter_name()
    return getattr(importlib.import_module(module), attr)


def main(argv: list[str] | None = None) -> int:
    """Start the server, run the command against it, stop the server; the command's exit status."""
    args = list(sys.argv[1:] if argv is None else argv)
    if args[:1] == ["--"]:
        args = args[1:]
    if not args:
        print("usage: python -m agent.optimise.with_server -- CMD...", file=sys.stderr)
        return 2
    srv = rcss_starter()(sync=True).start()
    try:
        cmd = [*args, "--server", f"{srv.host}:{srv.agent_port}", "--monitor-port", str(srv.monitor_port)]
        return subprocess.run(cmd, check=False).returncode
    finally:
        srv.stop()


if __name__ == "__main__":
    raise SystemExit(main())
