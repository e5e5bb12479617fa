"""Discrete PID velocity controller with anti-windup, one per controlled DOF (thesis §6.4.2).

The thesis uses "a simple PID controller" per DOF on the *velocity* of that DOF, run every 0.1 s.
This module implements the positional, discrete form, evaluated once per sample ``dt`` [s]::

    e_k   = r_k - y_k                                   error (set-point minus measurement)
    P_k   = Kp * e_k
    I_k   = I_{k-1} + Ki * dt * e_k                     (accumulated only when allowed, see below)
    D_k   = Kd * (e_k - e_{k-1}) / dt                   (0 on the first sample after a reset)
    u_k   = sat(Kff * r_k + P_k + I_k + D_k, -u_max, u_max)

The integral is stored already multiplied by ``Ki`` so that changing ``Ki`` online does not make
the output jump. ``Kff`` is a set-point feed-forward (0 gives the textbook PID).

Anti-windup (two mechanisms, both always on):

* **clamping**: the integral term alone is bounded to ``[-i_max, i_max]``;
* **conditional integration**: the integral is not advanced when the output is saturated (by this
  PID's own limit or, through ``saturated_high`` / ``saturated_low`` given to :meth:`Pid.update`,
  by the thruster allocation downstream) *and* the error would push it further into saturation.

Units are those of the DOF: for URIS surge/heave the measurement is [m/s] and the output a force
[N]; for pitch/yaw the measurement is [rad/s] and the output a torque [N·m].
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

__all__ = ["Pid", "PidGains", "PidState"]


@dataclass(frozen=True)
class PidGains:
    """Gains and limits of one PID.

    ``kp`` [out/(in)], ``ki`` [out/(in·s)], ``kd`` [out·s/in], ``kff`` [out/in], ``u_max`` and
    ``i_max`` [out]: e.g. for surge N/(m/s), N/(m), N·s/m, N/(m/s), N, N.
    """

    kp: float
    ki: float = 0.0
    kd: float = 0.0
    kff: float = 0.0
    u_max: float = math.inf
    i_max: float = math.inf

    def __post_init__(self) -> None:
        for name in ("kp", "ki", "kd", "kff", "u_max", "i_max"):
            value = getattr(self, name)
            if math.isnan(value):
                raise ValueError(f"PidGains.{name}: must be a number, got NaN")
        for name in ("kp", "ki", "kd", "kff"):
            if not math.isfinite(getattr(self, name)):
                raise ValueError(f"PidGains.{name}: must be finite")
        if self.u_max <= 0.0:
            raise ValueError(f"PidGains.u_max: must be > 0, got {self.u_max}")
        if self.i_max < 0.0:
            raise ValueError(f"PidGains.i_max: must be >= 0, got {self.i_max}")


@dataclass(frozen=True)
class PidState:
    """Internal variables after the last update (what the low-level controller publishes)."""

    setpoint: float = 0.0
    measurement: float = 0.0
    error: float = 0.0
    p_term: float = 0.0
    integral: float = 0.0  # the integral term I_k, already scaled by Ki [out]
    d_term: float = 0.0
    output: float = 0.0  # after this PID's saturation [out]
    saturated: bool = False


class Pid:
    """One discrete PID with anti-windup; call :meth:`update` once per sample."""

    def __init__(self, gains: PidGains, dt: float) -> None:
        if not (dt > 0.0 and math.isfinite(dt)):
            raise ValueError(f"Pid.dt: must be a positive sample time [s], got {dt}")
        self._gains = gains
        self._dt = dt
        self._state = PidState()
        self._prev_error: float | None = None

    @property
    def gains(self) -> PidGains:
        return self._gains

    @gains.setter
    def gains(self, gains: PidGains) -> None:
        """Change the gains online; the integral term is kept (re-clamped to the new ``i_max``)."""
        self._gains = gains
        clamped = _clamp(self._state.integral, gains.i_max)
        self._state = replace(self._state, integral=clamped)

    @property
    def dt(self) -> float:
        return self._dt

    @dt.setter
    def dt(self, dt: float) -> None:
        """Change the sample time [s] (e.g. when the object is served with another period)."""
        if not (dt > 0.0 and math.isfinite(dt)):
            raise ValueError(f"Pid.dt: must be a positive sample time [s], got {dt}")
        self._dt = dt

    @property
    def state(self) -> PidState:
        return self._state

    def reset(self) -> None:
        """Forget the integral and the previous error (e.g. when the controller is re-enabled)."""
        self._state = PidState()
        self._prev_error = None

    def update(
        self,
        setpoint: float,
        measurement: float,
        *,
        saturated_high: bool = False,
        saturated_low: bool = False,
    ) -> float:
        """Advance one sample and return the saturated output.

        ``saturated_high`` / ``saturated_low`` report that the actuators could not deliver the
        previous output in the positive / negative direction (thruster saturation); the integral
        then stops growing in that direction.
        """
        if not (math.isfinite(setpoint) and math.isfinite(measurement)):
            raise ValueError(
                f"Pid.update: set-point and measurement must be finite, "
                f"got {setpoint}, {measurement}"
            )
        g = self._gains
        error = setpoint - measurement
        p_term = g.kp * error
        d_term = 0.0 if self._prev_error is None else g.kd * (error - self._prev_error) / self._dt
        feed = g.kff * setpoint
        integral = self._state.integral
        candidate = _clamp(integral + g.ki * self._dt * error, g.i_max)
        raw = feed + p_term + candidate + d_term
        blocked_high = (raw > g.u_max or saturated_high) and error > 0.0
        blocked_low = (raw < -g.u_max or saturated_low) and error < 0.0
        if not (blocked_high or blocked_low):
            integral = candidate
        unsat = feed + p_term + integral + d_term
        output = _clamp(unsat, g.u_max)
        self._prev_error = error
        self._state = PidState(
            setpoint=setpoint,
            measurement=measurement,
            error=error,
            p_term=p_term,
            integral=integral,
            d_term=d_term,
            output=output,
            saturated=output != unsat,
        )
        return output


def _clamp(value: float, limit: float) -> float:
    return max(-limit, min(limit, value))
