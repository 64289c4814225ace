"""LIPM/ZMP preview-control walk generator feeding the exact coupled-hip solution (``naohip``).

Public API (see ``gait.walk`` for the per-cycle semantics):

- :func:`paper_walk` (name, trunk_pitch=0.0, model="3dssl", mode="coupled") - section 5 walks
- :func:`paper_generator` (same arguments) - that walk as a per-cycle :class:`WalkGenerator`
- :func:`run_walk` (plan, model, mode, trunk_pitch, cfg) - any scripted :class:`WalkPlan`
- :class:`WalkGenerator` - online, one :class:`GaitFrame` per 20 ms cycle; ``set_command``,
  ``stop``, ``step(trunk_pitch=None)``
- :class:`GaitConfig` - every gait parameter; :func:`paper_plan`, :class:`OmniPlanner`
- errors :class:`GaitError` > :class:`LimitError`, :class:`UnreachablePlan`
"""

from gait.config import GaitConfig, MassModel, SoleGeometry, mass_model, sole_geometry
from gait.errors import GaitError, LimitError, UnreachablePlan
from gait.footsteps import (
    PAPER_WALKS,
    Command,
    Footstep,
    Geometry,
    OmniPlanner,
    Phase,
    WalkPlan,
    check_command,
    paper_plan,
    paper_steps,
    plan_from_steps,
)
from gait.pose import Pose
from gait.preview import PreviewController, PreviewGains, preview_gains
from gait.walk import (
    GaitFrame,
    WalkGenerator,
    WalkResult,
    collect,
    envelope_commands,
    paper_generator,
    paper_walk,
    resolve,
    run_walk,
    sample_zmp,
)

__all__ = [
    "PAPER_WALKS",
    "Command",
    "Footstep",
    "GaitConfig",
    "GaitError",
    "GaitFrame",
    "Geometry",
    "LimitError",
    "MassModel",
    "OmniPlanner",
    "Phase",
    "Pose",
    "PreviewController",
    "PreviewGains",
    "SoleGeometry",
    "UnreachablePlan",
    "WalkGenerator",
    "WalkPlan",
    "WalkResult",
    "check_command",
    "collect",
    "envelope_commands",
    "mass_model",
    "paper_generator",
    "paper_plan",
    "paper_steps",
    "paper_walk",
    "plan_from_steps",
    "preview_gains",
    "resolve",
    "run_walk",
    "sample_zmp",
    "sole_geometry",
]
