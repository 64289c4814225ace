"""The runtime: the one player loop (later: team and match runners)."""

from agent.runtime.player import Player, Skill

__all__ = ["Player", "Skill"]
