"""Talking to rcssserver3d: ``frames`` (length-prefixed framing, no sockets), ``parse`` (messages
→ :class:`Perception`), ``perception`` (the value types), ``commands`` (effector commands),
``connection`` (the agent port), ``trainer`` (monitor port: ground truth, trainer commands) and
``embedded`` (the embedded simulator as a child process). Imports nothing from the rest of
``agent`` but ``agent.errors`` and ``agent.model``."""
