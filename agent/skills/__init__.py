"""Behaviours: walking sessions, balance feedback, fall detection, get-up motions."""
