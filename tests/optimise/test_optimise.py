"""nao3d optimize: params checked against the schema and config/ranges.py; tiny CMA-ES runs that
finish, checkpoint and resume to the same result, locally and on Ray; failed jobs are penalised.

The runs use the analytic task (a quadratic bowl computed in a subprocess from the candidate's
settings file); one test scores a real, short walk on the embedded simulator end to end.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

from agent.cli import main
from agent.optimise import (
    Job,
    JobResult,
    LocalPool,
    ParamsError,
    ParamSpace,
    RayPool,
    ResumeError,
    ServerSpec,
    make_task,
    optimise,
    parse_params,
    run_job,
)
from agent.optimise.tasks import analytic, walk_speed
from agent.settings import load_settings

try:
    import cma  # noqa: F401
except ImportError:
    cma = None
needs_cma = pytest.mark.skipif(cma is None, reason="cma is an optional extra: pip install -e '.[optimize]'")

PARAMS = {"omni": {"step_duration": [0.16, 0.26], "trunk_pitch": [4.0, 16.0]}}


def _space() -> ParamSpace:
    return parse_params(PARAMS, "test.toml")


def test_params_are_checked_against_schema_and_ranges() -> None:
    with pytest.raises(ParamsError, match=r"test.toml: unknown key omni.stride"):
        parse_params({"omni": {"stride": [0.1, 0.2]}}, "test.toml")
    with pytest.raises(ParamsError, match=r"test.toml: gait.step_height = \[0.0, 0.2\] is outside the allowed"):
        parse_params({"gait": {"step_height": [0.0, 0.2]}}, "test.toml")
    with pytest.raises(ParamsError, match=r"trunk_pitch = \[4.0, 30.0\] is outside the allowed range \[0.0, 20.0\]"):
        parse_params({"omni": {"trunk_pitch": [4.0, 30.0]}}, "test.toml")  # degrees in the file
    with pytest.raises(ParamsError, match="lo < hi"):
        parse_params({"omni": {"step_duration": [0.26, 0.16]}}, "test.toml")
    with pytest.raises(ParamsError, match="not a ranged number"):
        parse_params({"control": {"feed_forward": [0, 1]}}, "test.toml")


def test_start_is_the_current_value_and_toml_round_trips(tmp_path: Path) -> None:
    space = _space()
    s = load_settings(0)
    assert space.params[0].start == pytest.approx(s["omni.step_duration"])
    assert space.params[1].start == pytest.approx(math.degrees(s["omni.trunk_pitch"]))
    path = tmp_path / "c.toml"
    path.write_text(space.toml([0.5, 1.0], "header"))
    loaded = load_settings(0, path)  # the settings loader accepts it
    assert loaded["omni.step_duration"] == pytest.approx(0.21)
    assert math.degrees(loaded["omni.trunk_pitch"]) == pytest.approx(16.0)


def _files(out: Path) -> tuple[dict[str, dict[str, float]], list[dict[str, object]]]:
    with (out / "best.toml").open("rb") as f:
        best = tomllib.load(f)
    lines = [json.loads(x) for x in (out / "evaluations.jsonl").read_text().splitlines()]
    return best, lines


@needs_cma
def test_tiny_run_writes_results_and_resumes_to_the_same_result(tmp_path: Path) -> None:
    """2 parameters, 2 generations, 2 workers: uninterrupted, and 1 generation + resume."""
    space = _space()
    whole = optimise(analytic(space), space, tmp_path / "whole", LocalPool(2), budget=12, seed=3, popsize=6)
    assert [h.gen for h in whole.history] == [1, 2]
    best, lines = _files(tmp_path / "whole")
    assert len(lines) == 12 and min(ln["cost"] for ln in lines) == pytest.approx(whole.best_cost)
    assert best["omni"]["step_duration"] == pytest.approx(whole.best_values["omni.step_duration"])
    load_settings(0, tmp_path / "whole" / "best.toml")  # nao3d walk --config accepts it
    assert (tmp_path / "whole" / "progress.png").read_bytes()[:4] == b"\x89PNG"
    assert whole.best_cost < analytic_cost_at_start(space)  # it went downhill from the start

    part = optimise(analytic(space), space, tmp_path / "part", LocalPool(2), budget=6, seed=3, popsize=6)
    assert part.evaluations == 6 and (tmp_path / "part" / "state.pkl").exists()
    with pytest.raises(ResumeError, match="holds a run already"):
        optimise(analytic(space), space, tmp_path / "part", LocalPool(1), budget=12, seed=3, popsize=6)
    with pytest.raises(ResumeError, match="different run"):
        optimise(analytic(space), space, tmp_path / "part", LocalPool(1), budget=12, seed=4, popsize=6, resume=True)
    resumed = optimise(analytic(space), space, tmp_path / "part", LocalPool(2), budget=12, seed=3, popsize=6,
                       resume=True)
    assert resumed.evaluations == 12
    assert resumed.best_unit == whole.best_unit and resumed.best_cost == whole.best_cost
    assert [ln["unit"] for ln in _files(tmp_path / "part")[1]] == [ln["unit"] for ln in lines]


class _Interrupted(LocalPool):
    """Ctrl-C in the middle of generation 2: three of its jobs done, then KeyboardInterrupt."""

    def __init__(self, workers: int) -> None:
        super().__init__(workers)
        self.calls = 0

    def run(self, jobs, done):  # type: ignore[no-untyped-def]
        self.calls += 1
        if self.calls == 2:
            super().run(jobs[:3], done)
            raise KeyboardInterrupt
        return super().run(jobs, done)


@needs_cma
def test_a_run_interrupted_mid_generation_resumes_to_the_same_result(tmp_path: Path) -> None:
    space = _space()
    whole = optimise(analytic(space), space, tmp_path / "whole", LocalPool(2), budget=18, seed=8, popsize=6)
    with pytest.raises(KeyboardInterrupt):
        optimise(analytic(space), space, tmp_path / "cut", _Interrupted(2), budget=18, seed=8, popsize=6)
    assert len(_files(tmp_path / "cut")[1]) == 6  # generation 1 checkpointed, 2 not
    resumed = optimise(analytic(space), space, tmp_path / "cut", LocalPool(2), budget=18, seed=8, popsize=6,
                       resume=True)
    assert [h.gen for h in resumed.history] == [1, 2, 3]
    assert resumed.best_unit == whole.best_unit and resumed.history == whole.history
    def key(out: Path) -> list[tuple[object, ...]]:
        return [(ln["gen"], ln["i"], ln["unit"], ln["cost"]) for ln in _files(out)[1]]

    assert key(tmp_path / "cut") == key(tmp_path / "whole")  # same candidates, each once


def test_the_project_imports_without_cma_and_ray(tmp_path: Path) -> None:
    """The optional extras are optional: with cma and ray hidden, agent.optimise and the CLI import,
    and a run says what to install."""
    params = tmp_path / "p.toml"
    params.write_text("[omni]\nstep_duration = [0.16, 0.26]\n")
    code = ("import sys; sys.modules['cma'] = None; sys.modules['ray'] = None\n"
            "import agent.optimise, agent.cli\n"
            f"sys.exit(agent.cli.main(['optimize', 'analytic', '--params', {str(params)!r}, '--out', "
            f"{str(tmp_path / 'o')!r}]))")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert r.returncode == 1, r.stderr
    assert "nao3d optimize needs cma: pip install -e '.[optimize]'" in r.stderr


def analytic_cost_at_start(space: ParamSpace) -> float:
    """The bowl at the start point, computed here from its definition (minimum at 30 % of each range)."""
    return sum((u - 0.3) ** 2 for u in space.start_unit())


@needs_cma
def test_crashing_and_hanging_jobs_are_penalised_and_the_run_goes_on(tmp_path: Path) -> None:
    space = _space()
    task = analytic(space, crash_above=0.6)
    r = optimise(task, space, tmp_path / "crash", LocalPool(2), budget=12, seed=5, popsize=6)
    lines = _files(tmp_path / "crash")[1]
    crashed = [ln for ln in lines if ln["unit"][0] > 0.6]
    assert crashed, "the seed drew no candidate in the crash region; pick another"
    assert all(ln["cost"] == task.penalty and not ln["jobs"][0]["ok"] for ln in crashed)
    assert all("no JSON answer" in ln["jobs"][0]["error"] for ln in crashed)
    assert r.evaluations == 12 and r.best_cost < task.penalty
    hung = run_job(analytic(space, hang_above=0.0, timeout=2.0).jobs({}, 0)[0], space.toml([0.5, 0.5]))
    assert not hung.ok and "timed out after 2 s" in (hung.error or "")


@needs_cma
def test_cli_run_and_bad_input(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    params = tmp_path / "p.toml"
    params.write_text("[omni]\nstep_duration = [0.16, 0.26]\ntrunk_pitch = [4.0, 16.0]\n")
    out = tmp_path / "cli"
    assert main(["optimize", "analytic", "--params", str(params), "--workers", "2", "--budget", "12",
                 "--popsize", "6", "--out", str(out)]) == 0
    assert "best cost" in capsys.readouterr().out and (out / "best.toml").exists()
    bad = tmp_path / "bad.toml"
    bad.write_text("[omni]\nvx_max = [0.5, 2.5]\n")
    assert main(["optimize", "analytic", "--params", str(bad), "--out", str(tmp_path / "x")]) == 1
    assert f"{bad}: omni.vx_max = [0.5, 2.5] is outside the allowed range [0.0, 1.5]" in capsys.readouterr().err
    with pytest.raises(ValueError, match="HOST:PORT"):
        ServerSpec.parse("localhost")
    assert main(["optimize", "walk-speed", "--params", str(params), "--server", "127.0.0.1:3100",
                 "--workers", "2"]) == 1
    assert "give --workers 1" in capsys.readouterr().err


@needs_cma
def test_tiny_run_on_ray_local_matches_the_local_pool(tmp_path: Path) -> None:
    ray = pytest.importorskip("ray", reason="ray is an optional extra: pip install -e '.[optimize]'")
    space = _space()
    local = optimise(analytic(space), space, tmp_path / "local", LocalPool(2), budget=12, seed=3, popsize=6)
    try:
        on_ray = optimise(analytic(space), space, tmp_path / "ray", RayPool("local", 2), budget=12, seed=3,
                          popsize=6)
    finally:
        ray.shutdown()
    assert on_ray.best_unit == local.best_unit and on_ray.best_cost == local.best_cost
    assert on_ray.evaluations == 12


def test_walk_speed_scores_a_real_short_walk_on_the_embedded_simulator() -> None:
    """One walk-speed job end to end: `nao3d walk --json` in its own process, its own mjsim."""
    space = _space()
    task = walk_speed(space, ServerSpec(), seconds=2.0, runs=1, vx=0.3)
    jobs = task.jobs(space.values(space.start_unit()), 7)
    assert len(jobs) == 1 and "--start=-13,-4,0" in jobs[0].argv
    r = run_job(jobs[0], space.toml(space.start_unit()))
    assert r.ok, r.error
    assert r.data is not None and r.data["fell"] is False and r.data["server"] == "embedded"
    cost = task.score([r])
    assert cost == pytest.approx(-r.data["measured"]["dx"] / 2.0)
    assert -0.4 < cost < -0.05  # it walked forward, at no more than the commanded 0.3 m/s (with the ramp)


def test_failed_jobs_cost_the_tasks_penalty() -> None:
    space = _space()
    failed = JobResult(False, None, "exit -6, no JSON answer", 1.0)
    for name in ("walk-speed", "paper-walks", "getup", "analytic"):
        t = make_task(name, space, ServerSpec())
        n = len(t.jobs(space.values(space.start_unit()), 0))
        assert t.score([failed] * n) == t.penalty, name
    assert not run_job(Job(("no-such-program-nao3d",)), "").ok


def test_getup_task_runs_a_real_trial_on_the_embedded_simulator() -> None:
    """One get-up job end to end: tipped over onto its front, it stands again within the limit."""
    space = parse_params({"control": {"p_gain": [5.0, 10.0]}}, "test.toml")
    task = make_task("getup", space, ServerSpec())
    jobs = task.jobs(space.values(space.start_unit()), 0)
    assert [j.label for j in jobs] == ["get up from the front", "get up from the back"]
    r = run_job(jobs[0], space.toml(space.start_unit()))
    assert r.ok, r.error
    assert r.data is not None and r.data["stood"] == 1 and r.data["side"] == "front"
    (seconds,) = r.data["seconds"]
    assert 0.5 < seconds < 40.0
    assert task.score([r, r]) == pytest.approx(seconds / 40.0)


def test_paper_walks_cost_is_the_end_pose_error() -> None:
    task = make_task("paper-walks", _space(), ServerSpec())
    walked = JobResult(True, {"planned": {"dx": 0.1, "dy": 0.0, "dyaw": 0.0}, "fell": False,
                              "measured": {"dx": 0.097, "dy": 0.004, "dyaw": -359.0}}, None, 1.0)
    fell = JobResult(True, {"planned": {"dx": 0.1, "dy": 0.0, "dyaw": 0.0}, "fell": True, "measured": None}, None, 1.0)
    # 0.5 cm off (3-4-5) and 1 degree (−359° is +1°): 1.5; a fall counts 50
    assert task.score([walked] * 6) == pytest.approx(1.5)
    assert task.score([walked] * 5 + [fell]) == pytest.approx((5 * 1.5 + 50.0) / 6)


def test_rcssserver3d_jobs_get_their_own_server(monkeypatch: pytest.MonkeyPatch) -> None:
    """--server rcssserver3d: refused without a starter; with one, each job runs under
    agent.optimise.with_server, which starts a server and points the walk at it."""
    space = _space()
    monkeypatch.setenv("NAO3D_RCSS_STARTER", "no_such_module_nao3d:Starter")
    with pytest.raises(ValueError, match="--server rcssserver3d starts a local rcssserver3d"):
        ServerSpec.parse("rcssserver3d").check()
    root = Path(__file__).resolve().parents[2]
    monkeypatch.setenv("NAO3D_RCSS_STARTER", "tests.optimise.fake_rcss:Starter")
    monkeypatch.setenv("PYTHONPATH", str(root))
    server = ServerSpec.parse("rcssserver3d")
    server.check()
    job = walk_speed(space, server, seconds=1.0, runs=1, vx=0.3).jobs(space.values(space.start_unit()), 3)[0]
    assert job.argv[:4] == ("{python}", "-m", "agent.optimise.with_server", "--")
    r = run_job(job, space.toml(space.start_unit()))
    assert r.ok, r.error
    assert r.data is not None and r.data["server"].startswith("127.0.0.1:")  # walked on the started server
    assert r.data["fell"] is False and r.data["measured"]["dx"] > 0.05
