"""Skills: each takes a request and the world and returns an :class:`~agent.skills.action.Action`.

``walk`` (:class:`WalkSession`), ``balance`` (gyro/tilt feedback used by the walk), ``getup``
(key-frame get-up motions), ``motion`` (the latency-compensated servo), ``joints`` (the P law
with limits); skills read no settings files: their parameters are passed in.
"""
