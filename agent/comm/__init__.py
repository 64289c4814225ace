"""Talking to rcssserver3d: framing and parsing (``protocol``), the perception value types
(``perception``), the agent-port ``connection``, the monitor/``trainer`` client and the
``embedded`` simulator started as a child process. Imports nothing from the rest of ``agent``
but ``agent.errors`` and ``agent.model``."""
