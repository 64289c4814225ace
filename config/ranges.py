"""Allowed ranges of the tunable parameters, key → (lo, hi) inclusive, SI units (m, s, rad).

The one source of bounds: ``gait.GaitConfig`` checks its fields against :data:`GAIT`, the
settings loader (``agent.settings``) checks the files' values against every table, and an
optimiser can take its search box from here.
"""

from __future__ import annotations

import math

_deg = math.radians

#: ``gait.GaitConfig`` fields (and the [gait] / [omni] settings).
GAIT: dict[str, tuple[float, float]] = {
    "step_duration": (0.1, 2.0),
    "double_support_ratio": (0.05, 0.8),
    "step_height": (0.0, 0.08),
    "swing_ramp": (0.0, 0.5),
    "leg_bend": (0.0, 0.12),
    "preview_horizon": (0.3, 3.0),
    "vx_max": (0.0, 1.5),
    "vx_min": (-1.0, 0.0),
    "vy_max": (0.0, 1.0),
    "omega_max": (0.0, _deg(360.0)),
    "pitch_min": (_deg(-30.0), 0.0),
    "pitch_max": (0.0, _deg(40.0)),
    "accel_x": (0.05, 5.0),
    "accel_y": (0.05, 5.0),
    "accel_omega": (_deg(5.0), _deg(1440.0)),
}

#: The forward lean of omnidirectional walking ([omni] trunk_pitch).
OMNI: dict[str, tuple[float, float]] = {"trunk_pitch": (0.0, _deg(20.0))}

#: The joint servo ([control]).
CONTROL: dict[str, tuple[float, float]] = {"p_gain": (0.1, 50.0)}

#: Balance feedback and fall detection ([balance]).
BALANCE: dict[str, tuple[float, float]] = {
    "gyro_pitch_ankle": (-1.0, 1.0),
    "gyro_roll_ankle": (-1.0, 1.0),
    "gyro_roll_hip": (-1.0, 1.0),
    "tilt_pitch_ankle": (-3.0, 3.0),
    "tilt_roll_hip": (-3.0, 3.0),
    "damp_pitch_ankle": (-3.0, 3.0),
    "damp_roll_ankle": (-3.0, 3.0),
    "damp_roll_hip": (-3.0, 3.0),
    "heading_gain": (0.0, 5.0),
    "trim_threshold": (0.0, _deg(10.0)),
    "trim_max": (0.0, 5.0),
    "max_correction": (0.0, _deg(45.0)),
    "fall_angle": (_deg(10.0), _deg(90.0)),
}

#: Every table by settings section.
BY_SECTION: dict[str, dict[str, tuple[float, float]]] = {
    "gait": GAIT,
    "omni": {**GAIT, **OMNI},
    "control": CONTROL,
    "balance": BALANCE,
}
