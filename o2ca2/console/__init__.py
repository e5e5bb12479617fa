"""The supervision console (thesis §6.4.2, supervision computer): architecture control,
teleoperation and monitoring of a running o2ca2 system.

``o2ca2 console`` opens the Textual UI (:mod:`o2ca2.console.app`); ``o2ca2 enable | disable |
teleop | estop`` are the same actions from the command line (:mod:`o2ca2.console.commands`).
Everything goes through :class:`o2ca2.console.backend.Backend`, which only subscribes to published
state and calls services with timeouts on its own threads, so the UI never blocks on the robot and
the robot never waits for the UI.
"""

from __future__ import annotations

__all__: list[str] = []
