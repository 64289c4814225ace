"""mjsim: an embedded MuJoCo simulator that speaks rcssserver3d 0.7.3's protocol.

Command line: ``mjsim [--sync] [--agent-port 3100] [--monitor-port 3200]
[--realtime/--no-realtime] [--seed N] [--sync-timeout S] [--no-noise]``.

Python API (port 0 picks a free port)::

    import mjsim
    with mjsim.start_server(sync=True, agent_port=0, monitor_port=0, seed=0) as srv:
        ...  # agents connect to 127.0.0.1:srv.agent_port, monitors to srv.monitor_port
        truth = srv.snapshot()  # time, game time, play mode, score, ball, and per robot:
        truth.robots[0].torso_pos, truth.robots[0].torso_rot, truth.robots[0].joints_deg

The monitor port streams the same header and RSG/RDS scene graph as the real server (torso
and ball poses as SLT matrices, see ``mjsim.monitor``) and accepts the trainer commands.

Modules: ``field`` (sizes, landmarks and lines from ``config/field.toml``, shared with the
agent), ``robot`` (MJCF of the NAO from ``config.nao_model()``), ``world`` (ball, robots,
physics), ``perceptors`` (perception messages, vision), ``referee`` (the rules: play modes, goals,
robot types, start spots, beams, kick-off positions), ``monitor`` (scene graph), ``server``
(sockets, dispatch, the cycle, sync mode, trainer commands; carries out the referee's
decisions), ``sexp`` (framing and S-expressions), ``render`` (PNG frames), ``cli``.
"""

from mjsim.server import RobotTruth, Server, ServerHandle, Snapshot, start_server

__all__ = ["RobotTruth", "Server", "ServerHandle", "Snapshot", "start_server"]
