"""URIS actuator objects (thesis §6.1.2, §6.4.2): the four thrusters X1, X2, Z1, Z2."""
