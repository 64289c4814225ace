"""Benchmark servers in sync mode: simulated seconds per wall second, protocol included.

The same minimal client (in this process: connect, scene, init, beam, then zero velocities +
``(syn)`` every cycle, in lockstep) measures 1 agent and 2 v 2 agents on:
  * the embedded simulator (mjsim, started in a child process for each run);
  * the reference, rcssserver3d 0.7.3, in the same run: ``--rcss`` starts a local one for each run
    (binary from env ``RCSS_BIN``, else ``rcssserver3d`` on ``PATH``, else the install prefix
    /opt/rcssserver3d; sync mode, single-threaded), ``--server HOST:PORT`` uses a running one (it
    must be in sync mode, with no other agents).
Runs alternate between the servers (``--repeat`` rounds); each figure is the best and the median;
the ratio embedded / reference is of the best figures (goal: >= 1, issue #12). "server alone" is
simulated seconds per CPU second of the server process (local servers only). Only the timed cycles
count: rcssserver3d takes seconds to build each robot, the embedded simulator a fraction of one.

    python scripts/bench_sim.py [--seconds 20] [--repeat 3] [--rcss | --server HOST:PORT] [--quick] [--json]
"""

from __future__ import annotations

import argparse
import json
import math
import multiprocessing as mp
import os
import signal
import socket
import statistics
import struct
import sys
import time
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))
from benchutil import machine  # noqa: E402

from agent.comm.rcss_local import LocalRcssServer  # noqa: E402

EFFECTORS = [
    "he1", "he2", "rae1", "rae2", "rae3", "rae4", "lae1", "lae2", "lae3", "lae4",
    "rle1", "rle2", "rle3", "rle4", "rle5", "rle6", "lle1", "lle2", "lle3", "lle4", "lle5",
    "lle6",
]
ZERO = "".join(f"({e} 0)" for e in EFFECTORS) + "(syn)"
SETTLE = 52  # cycles of join, beam and settling before the timed cycles


def _serve(q: mp.Queue) -> None:
    import mjsim

    srv = mjsim.Server(sync=True, agent_port=0, monitor_port=0, seed=0)
    signal.signal(signal.SIGTERM, lambda *_: srv.stop())
    q.put(srv.agent_port)
    srv.run()


class _Client:
    """A minimal agent connection (the client shares the machine with the server)."""

    def __init__(self, host: str, port: int) -> None:
        self.s = socket.create_connection((host, port), timeout=300)  # robots build slowly under load
        self.s.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        self.buf = bytearray(1 << 17)
        self.view = memoryview(self.buf)
        self.start = self.end = 0  # unread bytes: buf[start:end]

    def send(self, text: str) -> None:
        self.send_frame(_frame(text))

    def send_frame(self, data: bytes) -> None:
        self.s.sendall(data)

    def recv(self) -> int:
        """Read one whole message; returns its length."""
        while True:
            have = self.end - self.start
            if have >= 4:
                (n,) = struct.unpack_from(">I", self.buf, self.start)
                if have >= 4 + n:
                    self.start += 4 + n
                    return n
            if self.start:  # keep the unread tail at the front
                self.buf[:have] = self.buf[self.start : self.end]
                self.start, self.end = 0, have
            if self.end == len(self.buf):  # a message larger than the buffer
                self.view.release()
                self.buf.extend(bytes(len(self.buf)))
                self.view = memoryview(self.buf)
            got = self.s.recv_into(self.view[self.end :])
            if not got:
                raise ConnectionError("server closed the connection")
            self.end += got

    def close(self) -> None:
        self.view.release()
        self.s.close()


def _frame(text: str) -> bytes:
    d = text.encode()
    return struct.pack(">I", len(d)) + d


def drive(host: str, port: int, n_agents: int, seconds: float, pid: int | None = None) -> tuple[float, float]:
    """Connect ``n_agents`` agents, settle, then time ``seconds`` of lockstep cycles.

    Returns (wall s, CPU s of the server process ``pid``, NaN without) of the timed cycles only:
    building robots takes rcssserver3d seconds each, which is not what is measured here.
    """
    # connect everybody first: in sync mode the server then waits for every scene, so
    # all robots are built in the same cycle and the lockstep below cannot deadlock
    clients = [_Client(host, port) for _ in range(n_agents)]
    try:
        for c in clients:
            c.send("(scene rsg/agent/nao/nao_hetero.rsg 0)")
        replies = [0] * n_agents
        for _ in range(SETTLE):  # join, beam, settle (lockstep)
            for k, c in enumerate(clients):
                c.recv()
                replies[k] += 1
                if replies[k] == 1:
                    c.send(f"(init (unum {k // 2 + 1})(teamname {'AB'[k % 2]}))(syn)")
                elif replies[k] == 2:
                    c.send(f"(beam {-2.0 - k} {k * 0.7} 0)(syn)")
                else:
                    c.send(ZERO)
        cycles = int(seconds / 0.02)
        zero = _frame(ZERO)
        cpu0 = _cpu_seconds(pid) if pid else math.nan
        t0 = time.perf_counter()
        for _ in range(cycles):
            for c in clients:
                c.recv()
                c.send_frame(zero)
        wall = time.perf_counter() - t0
        return wall, (_cpu_seconds(pid) - cpu0) if pid else math.nan
    finally:
        for c in clients:
            c.close()


def run_embedded(n_agents: int, seconds: float) -> tuple[float, float]:
    """(simulated s per wall s, simulated s per server CPU s) on a fresh embedded simulator."""
    q: mp.Queue = mp.Queue()
    proc = mp.Process(target=_serve, args=(q,), daemon=True)
    proc.start()
    port = q.get(timeout=60)
    try:
        wall, cpu = drive("127.0.0.1", port, n_agents, seconds, proc.pid)
    finally:
        proc.terminate()
    proc.join(5)
    simulated = int(seconds / 0.02) * 0.02
    return simulated / wall, simulated / cpu if cpu > 0 else math.nan


# --- the reference server ---------------------------------------------------------------------


def _cpu_seconds(pid: int) -> float:
    """utime + stime of a process (Linux /proc)."""
    fields = Path(f"/proc/{pid}/stat").read_text().rpartition(")")[2].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def run_rcss_local(n_agents: int, seconds: float) -> tuple[float, float]:
    """(simulated s per wall s, simulated s per server CPU s) on a fresh local rcssserver3d."""
    srv = LocalRcssServer(sync=True).start()
    try:
        wall, cpu = drive(srv.host, srv.agent_port, n_agents, seconds, srv.proc.pid)
    finally:
        srv.stop()
    simulated = int(seconds / 0.02) * 0.02
    return simulated / wall, simulated / cpu if cpu > 0 else math.nan


def run_remote(host: str, port: int, n_agents: int, seconds: float) -> tuple[float, float]:
    wall, _ = drive(host, port, n_agents, seconds)
    time.sleep(1.0)  # let the server drop the agents before the next run
    return int(seconds / 0.02) * 0.02 / wall, float("nan")


def _nulls(x: Any) -> Any:
    """NaN (not measured) as JSON null."""
    if isinstance(x, dict):
        return {k: _nulls(v) for k, v in x.items()}
    return None if isinstance(x, float) and math.isnan(x) else x


def main(argv: list[str] | None = None) -> int:
    """Print the benchmark figures."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--seconds", type=float, default=20.0, help="simulated seconds per run")
    p.add_argument("--repeat", type=int, default=3, help="runs per server and team size")
    ref = p.add_mutually_exclusive_group()
    ref.add_argument("--rcss", action="store_true", help="start a local rcssserver3d as the reference")
    ref.add_argument("--server", metavar="HOST:PORT", help="a running server in sync mode as the reference")
    p.add_argument("--no-embedded", action="store_true", help="measure the reference only")
    p.add_argument("--agents", default="1,4", help="team sizes to measure (4: 2 v 2)")
    p.add_argument("--quick", action="store_true", help="5 simulated s, 1 run each")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of text")
    a = p.parse_args(argv)
    seconds, repeat = (5.0, 1) if a.quick else (a.seconds, a.repeat)

    servers: dict[str, Any] = {}
    if not a.no_embedded:
        servers["embedded"] = run_embedded
    note = "reference: none (--rcss or --server HOST:PORT to measure rcssserver3d in the same run)"
    if a.rcss:
        try:
            binary = LocalRcssServer(sync=True).binary
            servers["rcssserver3d"] = lambda n, s: run_rcss_local(n, s)
            note = f"reference: local rcssserver3d {binary}"
        except Exception as e:  # noqa: BLE001 - say why, measure the rest
            note = f"reference: no local rcssserver3d ({e})"
    elif a.server:
        host, _, port = a.server.rpartition(":")
        servers["server"] = lambda n, s: run_remote(host or "127.0.0.1", int(port), n, s)
        note = f"reference: the server at {a.server}"
    if not a.json:
        print(f"machine: {machine()}")
        print(note)
        print(f"{repeat} runs of {seconds:g} simulated s each; simulated s per wall s, best / median", flush=True)

    results: dict[str, Any] = {}
    for n in (int(x) for x in a.agents.split(",")):
        label = "1 agent" if n == 1 else ("2 v 2" if n == 4 else f"{n} agents")
        runs: dict[str, list[tuple[float, float]]] = {k: [] for k in servers}
        for _ in range(repeat):  # alternate: load changes hit every server alike
            for k, fn in servers.items():
                try:
                    runs[k].append(fn(n, seconds))
                except (OSError, RuntimeError) as e:  # say so, measure the rest
                    print(f"{label}: a run on {k} failed: {type(e).__name__}: {e}", file=sys.stderr)
        runs = {k: v for k, v in runs.items() if v}
        row: dict[str, Any] = {}
        for k, rs in runs.items():
            w = [r[0] for r in rs]
            c = [r[1] for r in rs]
            row[k] = {"best": max(w), "median": statistics.median(w), "cpu_best": max(c)}
        refs = [k for k in row if k != "embedded"]
        if "embedded" in row and refs:
            row["ratio"] = row["embedded"]["best"] / row[refs[0]]["best"]
            row["cpu_ratio"] = row["embedded"]["cpu_best"] / row[refs[0]]["cpu_best"]
        results[label] = row
        if not a.json:
            parts = []
            for k, v in row.items():
                if k in ("ratio", "cpu_ratio"):
                    continue
                cpu = "" if v["cpu_best"] != v["cpu_best"] else f", server alone {v['cpu_best']:.1f}/CPU s"
                parts.append(f"{k} {v['best']:6.1f} / {v['median']:<6.1f}x{cpu}")
            ratio = ""
            if "ratio" in row:
                ratio = f";  embedded / reference {row['ratio']:.2f}"
                if row["cpu_ratio"] == row["cpu_ratio"]:
                    ratio += f" (per server CPU s {row['cpu_ratio']:.2f})"
            print(f"{label:8s}: " + ";  ".join(parts) + ratio, flush=True)
    load = os.getloadavg()[0]
    if a.json:
        print(json.dumps(_nulls({"machine": machine(), "reference": note, "seconds": seconds,
                                 "repeat": repeat, "results": results}), indent=1))
    else:
        print(f"(load average now {load:.1f} on {os.cpu_count()} CPUs; goal: embedded / reference >= 1)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
