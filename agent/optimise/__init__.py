"""CMA-ES over the agent's settings (``nao3d optimize``): declared parameters, tasks scored by
real trials in their own processes, local or Ray parallelism, checkpoints and resume.

``cma`` and ``ray`` are optional (``pip install -e ".[optimize]"``): this package imports
without them and says which is missing when a run needs it.
"""

from agent.optimise.evaluate import Job, JobResult, LocalPool, OptimiseDependencyError, RayPool, run_job
from agent.optimise.params import Param, ParamsError, ParamSpace, load_params, parse_params
from agent.optimise.run import Generation, Result, ResumeError, optimise, plot_progress
from agent.optimise.tasks import TASKS, ServerSpec, ServerSpecError, Task, make_task

__all__ = ["TASKS", "Generation", "Job", "JobResult", "LocalPool", "OptimiseDependencyError", "Param",
           "ParamSpace", "ParamsError", "RayPool", "Result", "ResumeError", "ServerSpec", "ServerSpecError",
           "Task", "load_params", "make_task", "optimise", "parse_params", "plot_progress", "run_job"]
