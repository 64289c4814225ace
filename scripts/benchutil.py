"""Shared by the benchmark scripts: the machine line their figures are labelled with, best/median."""

from __future__ import annotations

import os
import platform
import statistics
import time
from collections.abc import Callable, Sequence
from pathlib import Path


def machine() -> str:
    """CPUs, CPU model (from /proc/cpuinfo), Python, date and load: the label of absolute figures."""
    model = platform.processor() or "unknown CPU"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.partition(":")[2].strip()
                break
    except OSError:
        pass
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    return (f"{os.cpu_count()} CPUs, {model}, Python {platform.python_version()}, "
            f"{time.strftime('%Y-%m-%d %H:%M')}, load {load:.1f}")


def best_median(xs: Sequence[float]) -> tuple[float, float]:
    """(best, median) of repeated measurements (best: least disturbed by other processes)."""
    return min(xs), statistics.median(xs)


def per_call(fn: Callable[[], object], calls: int) -> float:
    """Seconds per call of ``fn`` over ``calls`` calls."""
    t0 = time.perf_counter()
    for _ in range(calls):
        fn()
    return (time.perf_counter() - t0) / calls
