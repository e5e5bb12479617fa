"""The console's panels: objects, architecture control, teleoperation, monitoring."""
