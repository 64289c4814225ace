"""Benchmark mjsim in sync mode: simulated seconds per wall second, protocol included.

Runs the server in a child process and 1 agent, then 2 v 2 agents (zero velocities + syn)
in this process, and prints the speed relative to real time.

    /tmp/venv/bin/python scripts/bench_sim.py [--seconds 20]
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import os
import socket
import struct
import time

EFFECTORS = [
    "he1", "he2", "rae1", "rae2", "rae3", "rae4", "lae1", "lae2", "lae3", "lae4",
    "rle1", "rle2", "rle3", "rle4", "rle5", "rle6", "lle1", "lle2", "lle3", "lle4", "lle5",
    "lle6",
]
ZERO = "".join(f"({e} 0)" for e in EFFECTORS) + "(syn)"


def _serve(q: mp.Queue, done: mp.Queue) -> None:
    import signal

    import mjsim

    srv = mjsim.Server(sync=True, agent_port=0, monitor_port=0, seed=0)
    signal.signal(signal.SIGTERM, lambda *_: srv.stop())
    q.put(srv.agent_port)
    cpu0 = time.process_time()
    srv.run()
    done.put((time.process_time() - cpu0, srv.world.time))


class _Client:
    """A minimal agent connection (the client shares the 2-core machine with the server)."""

    def __init__(self, port: int) -> None:
        self.s = socket.create_connection(("127.0.0.1", port))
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


def _frame(text: str) -> bytes:
    d = text.encode()
    return struct.pack(">I", len(d)) + d


def run(n_agents: int, seconds: float) -> tuple[float, float]:
    """(simulated s per wall s, simulated s per server CPU s) for ``n_agents`` agents."""
    q: mp.Queue = mp.Queue()
    done: mp.Queue = mp.Queue()
    proc = mp.Process(target=_serve, args=(q, done), daemon=True)
    proc.start()
    port = q.get(timeout=30)
    try:
        # connect everybody first: in sync mode the server then waits for every scene, so
        # all robots are built in the same cycle and the lockstep below cannot deadlock
        clients = [_Client(port) for _ in range(n_agents)]
        for c in clients:
            c.send("(scene rsg/agent/nao/nao_hetero.rsg 0)")
        replies = [0] * n_agents
        for _ in range(52):  # join, beam, settle (lockstep)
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
        t0 = time.perf_counter()
        for _ in range(cycles):
            for c in clients:
                c.recv()
                c.send_frame(zero)
        wall = time.perf_counter() - t0
    finally:
        proc.terminate()
    cpu, simulated = done.get(timeout=30)
    proc.join(5)
    return cycles * 0.02 / wall, simulated / cpu


def main() -> None:
    """Print the benchmark figures."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--seconds", type=float, default=20.0, help="simulated seconds per run")
    args = p.parse_args()
    for n, label, goal in ((1, "1 agent", "goal >= 50; rcssserver3d 0.7.3: ~46"),
                           (4, "2 v 2  ", "goal >= 20; rcssserver3d 0.7.3 with 2: ~28")):
        wall, cpu = run(n, args.seconds)
        print(f"{label}: {wall:6.1f} x real time ({goal}); server alone "
              f"{cpu:6.1f} simulated s per CPU s", flush=True)
    print(f"(load average now {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs)")


if __name__ == "__main__":
    main()
