"""Generated modules and IDL of the actuator interfaces."""
