"""Soccer: settings, the go-to-point controller and the per-cycle behaviour of a player."""

from agent.soccer.behaviour import SoccerPlayer
from agent.soccer.control import Target, goto_command, keeper_target, lineup_target
from agent.soccer.settings import SoccerSettings, soccer_settings

__all__ = ["SoccerPlayer", "SoccerSettings", "Target", "goto_command", "keeper_target", "lineup_target",
           "soccer_settings"]
