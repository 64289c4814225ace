"""Open-loop fidelity against rcssserver3d without the real server.

tests/fixtures/fidelity holds rcssserver3d 0.7.3's recordings of the open-loop scenarios of
scripts/fidelity.py (torso and feet from its monitor stream, joint angles from the perceptions;
made with ``python scripts/fidelity.py --group open --record tests/fixtures/fidelity``). The
embedded simulator runs the same joint-velocity profiles with the calibrated physics and must stay
within the tolerances below: at least 2x the worst value the calibrated physics reached on mujoco
4.0.1 and 4.1.0. The default physics exceeds some of them (the reason for the calibration).
"""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path
from types import ModuleType

import pytest

ROOT = Path(__file__).resolve().parents[2]
FIXTURES = ROOT / "tests" / "fixtures" / "fidelity"


def _fidelity() -> ModuleType:
    spec = importlib.util.spec_from_file_location("fidelity", ROOT / "scripts" / "fidelity.py")
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    sys.modules["fidelity"] = mod  # (dataclasses look their module up)
    spec.loader.exec_module(mod)
    return mod


FID = _fidelity()

#: scenario -> (torso RMS cm, feet RMS cm, tilt RMS deg, |heading at the end| deg): 2x the worst
#: of the calibrated physics on mujoco 4.0.1 and 4.1.0 (floors 0.5 cm / 0.5 deg / 1 deg heading).
#: Measured (4.0.1 and 4.1.0 alike within 0.03): squat 0.3/0.15/0.2/0.0, sway 0.45/0.52/0.39/0.25,
#: lift 2.04/1.12/3.06/0.37, hipswing 0.37/0.88/0.69/0.0 (legacy physics: 2.8 cm, tilt 12.9, the
#: hip stuck beyond its stop), fall 2.54/0.66/4.08/0.0, replay-turn 1.35/0.81/2.28/7.69 (the
#: turn's open-loop gap, not closed by the calibration: see README). replay-forward (0.5 m/s for
#: 4 s, open loop: 18 cm, 17 deg apart) diverges too fast for a fixture check: fidelity.py shows it.
TOLERANCES: dict[str, tuple[float, float, float, float]] = {
    "squat": (0.6, 0.5, 0.5, 1.0),
    "sway": (0.9, 1.1, 0.8, 1.0),
    "lift": (4.1, 2.3, 6.2, 1.0),
    "hipswing": (0.8, 1.8, 1.4, 1.0),
    "fall": (5.1, 1.4, 8.2, 1.0),
    "replay-turn": (2.7, 1.7, 4.6, 15.4),
}


@pytest.mark.parametrize("name", sorted(TOLERANCES))
def test_open_loop_matches_rcssserver3d(name: str) -> None:
    ref = json.loads((FIXTURES / f"{name}.json").read_text())
    d = FID.compare_open_loop(FID.run_open(name, "embedded", "calibrated"), ref)
    torso, feet, tilt, yaw = TOLERANCES[name]
    print(f"\n{name}: torso {d.torso_cm:.2f} cm, feet {d.feet_cm:.2f} cm, tilt {d.tilt_deg:.2f} deg, "
          f"yaw {d.yaw_end_deg:+.2f} deg")
    assert d.torso_cm <= torso and d.feet_cm <= feet and d.tilt_deg <= tilt and abs(d.yaw_end_deg) <= yaw
    # fallen or standing alike at the end
    assert abs(d.up_ref - d.up_emb) < 0.3


def test_the_comparison_sees_a_difference() -> None:
    """A recording compared with itself is 0; with another scenario's it is not."""
    a = json.loads((FIXTURES / "squat.json").read_text())
    b = json.loads((FIXTURES / "fall.json").read_text())
    same = FID.compare_open_loop(a, a)
    assert same.torso_cm == pytest.approx(0, abs=1e-9) and same.joints_deg == pytest.approx(0, abs=1e-9)
    other = FID.compare_open_loop(a, b)
    assert other.torso_cm > 5 and other.tilt_deg > 20
