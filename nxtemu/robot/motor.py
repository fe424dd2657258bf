"""NXT motor models, advanced in closed form between VM events, and the speed profiles they follow.

Both models make the shaft speed piecewise exponential in time at constant power: the first-order
model by definition, the DC motor because its electrical time constant (~1 ms) is far below any
event interval, so the current is quasi-static and the mechanical equation is linear, apart from
the sign of Coulomb friction, which only splits the interval where the speed reaches zero. The
plant needs the speed over the whole interval, not only at its end, so `advance` returns it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from nxtemu.robot.config import RobotConfig, WheelConfig

# A transient whose whole remaining angle (|a| * tau) is below this is dropped, so a motor that
# has settled runs at constant speed and the plant can use its exact arc: 1e-13 rad is 3e-15 m
# of wheel travel.
SETTLED_RAD = 1e-13


# Encoder noise is clipped to what the brick's 32-bit encoder count can hold.
NOISE_LIMIT = 2.0 ** 31 - 1

def _lag(x: float | np.ndarray) -> float | np.ndarray:
    """x - (1 - exp(-x)) >= 0, the angle an exponential approach loses; a series where it cancels."""
    if isinstance(x, float):  # the motors' scalar calls: math is ~10x faster than numpy here
        return x * x * (0.5 - x * (1 / 6 - x * (1 / 24 - x / 120))) if x < 1e-3 else x + math.expm1(-x)
    series = x * x * (0.5 - x * (1 / 6 - x * (1 / 24 - x / 120)))
    return np.where(x < 1e-3, series, x + np.expm1(-x))


@dataclass(frozen=True)
class Segment:
    """Speed w_ss + a * exp(-(t - start) / tau) on [start, end]; the angle there is phi0 at start.

    Times are from the start of the interval; a == 0 is a constant speed.
    """

    start: float
    end: float
    w_ss: float
    a: float
    tau: float
    phi0: float

    def speed(self, t: float | np.ndarray) -> float | np.ndarray:
        if self.a == 0.0:
            return self.w_ss + 0.0 * t
        x = -(t - self.start) / self.tau
        return self.w_ss + self.a * (math.exp(x) if isinstance(x, float) else np.exp(x))

    def angle(self, t: float | np.ndarray) -> float | np.ndarray:
        s = t - self.start
        if self.a == 0.0:
            return self.phi0 + self.w_ss * s
        # Written from the starting speed w_ss + a, so a start from rest never goes negative.
        return self.phi0 + (self.w_ss + self.a) * s - self.a * self.tau * _lag(s / self.tau)

    @cached_property
    def settles(self) -> float:
        """When the transient's remaining angle, |a| tau exp(-(t - start) / tau), falls below
        SETTLED_RAD: from then on the speed is w_ss to far below round-off of the pose (worked
        out once: the plant asks it at every cut of an interval)."""
        remaining = abs(self.a) * self.tau
        if self.a == 0.0 or remaining <= SETTLED_RAD:  # the log's 0 (never log(0.0): a subnormal a)
            return self.start
        return self.start + self.tau * math.log(remaining / SETTLED_RAD)

    def scaled(self, k: float) -> Segment:
        return Segment(self.start, self.end, k * self.w_ss, k * self.a, self.tau, k * self.phi0)

    @classmethod
    def approach(cls, start: float, end: float, w0: float, w_ss: float, tau: float, phi0: float) -> Segment:
        """From speed w0 toward w_ss with time constant tau; constant once settled (SETTLED_RAD)."""
        a = w0 - w_ss
        return cls(start, end, w_ss, 0.0 if abs(a) * tau < SETTLED_RAD else a, tau, phi0)


@dataclass(frozen=True)
class SpeedProfile:
    """A shaft speed [rad/s] over [0, duration] as consecutive segments, and its angle increment."""

    segments: tuple[Segment, ...]

    @classmethod
    def constant(cls, speed: float, duration: float) -> SpeedProfile:
        return cls((Segment(0.0, duration, speed, 0.0, math.inf, 0.0),))

    @property
    def duration(self) -> float:
        return self.segments[-1].end

    def segment_at(self, t: float) -> Segment:
        for segment in self.segments:
            if t <= segment.end:
                return segment
        return self.segments[-1]

    def speed(self, t: float) -> float:
        return float(self.segment_at(t).speed(t))

    def angle(self, t: float) -> float:
        return float(self.segment_at(t).angle(t))

    def scaled(self, k: float) -> SpeedProfile:
        """The profile seen through a gear, a reversal or slip: every speed times k."""
        return SpeedProfile(tuple(segment.scaled(k) for segment in self.segments))


class Motor:
    """One NXT motor port: the commanded power, the shaft's angle and speed, and its encoder.

    `gain` scales the motor's strength (the left/right mismatch disturbance); `wheel` is how this
    motor differs from the nominal one (its own gain, time scale and encoder offset); `rng` draws
    the encoder noise (none without it), once per advance, so every read at one instant agrees.
    Both models take the power as an averaged drive; `coast` (bFloatDuringInactiveMotorPWM)
    matters at power 0 only, though on the NXT it also shapes the PWM's off-phase.
    """

    def __init__(self, robot: RobotConfig, *, gain: float = 1.0, rng: np.random.Generator | None = None,
                 quantised: bool = True, wheel: WheelConfig = WheelConfig()):
        self.robot = robot
        self.quantised = quantised  # False: the encoder reads exact degrees (nxtemu.brick.fidelity)
        self.config = robot.motor
        self.gain = gain * wheel.gain
        self.time_scale = wheel.time_scale
        self.encoder_offset = wheel.encoder_offset_deg
        self.coast = robot.float_during_inactive_pwm
        self.power = 0
        self.angle = 0.0  # rad, since the start
        self.speed = 0.0  # rad/s
        self.direction = 1  # -1 for a port the program configured `reversed`: it sees -angle
        self._zero = 0.0
        self._noise = 0
        self._rng = rng if robot.disturbances.encoder_noise_counts > 0 else None
        # advance's direct path: the first-order model without encoder noise
        self._direct = self._rng is None and self.config.model != "dc"
        self._target_power: float | None = None  # the power and coast _target is for
        self._target_coast = False
        self._target = (0.0, 0.0)

    def command(self, power: float) -> None:
        """Drive the motor at `power` from now on, as applied: the drivetrain clamps it to
        +-100 (and counts the clamp) before it gets here."""
        self.power = power

    def profile(self, dt: float, start_speed: float | None = None) -> SpeedProfile:
        """The speed over the next dt seconds at the present power, without moving the motor;
        from `start_speed` instead of the present speed when given (the plant integrates a
        whole interval of constant power from the speed it started with)."""
        w0 = self.speed if start_speed is None else start_speed
        if self.config.model == "dc":
            return SpeedProfile(self._dc_segments(dt, w0))
        w_ss, tau = self._first_order_target()
        return SpeedProfile((Segment.approach(0.0, dt, w0, w_ss, tau, 0.0),))

    def advance(self, dt: float) -> None:
        """Move the shaft over dt seconds at constant power.

        The first-order model without encoder noise takes a direct path, the same arithmetic as
        its one Segment's `angle(dt)` and `speed(dt)` without building it (this runs at every
        event, on every port); a motor at rest with nothing to drive it stays as it is, and the
        steady speed and time constant are worked out again only when the power or the coast
        setting has changed."""
        if self._direct:
            w0, power = self.speed, self.power
            if w0 == 0.0 and power == 0:  # at rest, undriven: w_ss is 0, so nothing moves
                return
            if power != self._target_power or self.coast != self._target_coast:
                self._target_power, self._target_coast = power, self.coast
                self._target = self._first_order_target()
            w_ss, tau = self._target
            a = w0 - w_ss
            if abs(a) * tau < SETTLED_RAD:  # Segment.approach: settled, a constant speed
                if w0 == 0.0 and w_ss == 0.0:
                    return
                self.angle += 0.0 + w_ss * dt
                self.speed = w_ss + 0.0 * dt
            else:
                x = dt / tau  # _lag(x) written out, the same arithmetic
                lag = x * x * (0.5 - x * (1 / 6 - x * (1 / 24 - x / 120))) if x < 1e-3 else x + math.expm1(-x)
                self.angle += 0.0 + (w_ss + a) * dt - a * tau * lag
                self.speed = w_ss + a * math.exp(-(dt - 0.0) / tau)
            return
        profile = self.profile(dt)
        self.angle += profile.angle(dt)
        self.speed = profile.speed(dt)
        if self._rng is not None and dt > 0:
            sigma = self.robot.disturbances.encoder_noise_counts
            draw = float(self._rng.normal(0.0, sigma))  # inf for the largest sigmas a config allows
            self._noise = int(round(min(max(draw, -NOISE_LIMIT), NOISE_LIMIT)))

    @property
    def encoder(self) -> int | float:
        """Degrees since the last reset in the program's direction, floored (plus noise, if
        enabled); exact, as a float, when not `quantised`.

        Floor, not truncation toward zero: a quadrature encoder's counts are 1-degree bins
        everywhere, and truncation would make the bin around the reset point 2 degrees wide.
        The 1e-9 absorbs round-off on whole degrees.
        """
        if not self.quantised:
            return self.direction * math.degrees(self.angle - self._zero) + self._noise
        # count(), written out: read at every encoder read
        return math.floor(self.direction * math.degrees(self.angle - self._zero) + self.encoder_offset
                          + 1e-9) + self._noise

    def count(self, angle: float | None = None) -> int:
        """The count without noise, at the present angle or at `angle`: what the firmware's
        target check sees."""
        angle = self.angle if angle is None else angle
        return math.floor(self.direction * math.degrees(angle - self._zero) + self.encoder_offset + 1e-9)

    def absolute_count(self) -> int:
        """The count since the start, untouched by resets: what the firmware regulates on."""
        return math.floor(self.direction * math.degrees(self.angle) + self.encoder_offset + 1e-9)

    def reset_encoder(self) -> None:
        """What writing any value to nMotorEncoder[] does: the count restarts at 0 here."""
        self._zero = self.angle
        self._noise = 0

    def steady(self) -> tuple[float, float]:
        """(w_ss, tau) at the present power and coasting, as `advance` keeps them: worked out
        again only when either has changed (the first-order model)."""
        if self.power != self._target_power or self.coast != self._target_coast:
            self._target_power, self._target_coast = self.power, self.coast
            self._target = self._first_order_target()
        return self._target

    def _first_order_target(self) -> tuple[float, float]:
        """Steady-state speed [rad/s] and time constant at the present power and coasting."""
        return self.target(self.power, self.coast)

    def target(self, power: float, coast: bool) -> tuple[float, float]:
        """Steady-state speed [rad/s] and time constant at `power` (as applied) and `coast`:
        the paper's calibration, inverted.

        power = slope * deg/s + offset gives deg/s = (|p| - offset) / slope with the sign of p
        (negative power mirrors positive), scaled by battery_v / nominal_v.
        """
        cfg, magnitude = self.config, abs(power)
        if magnitude == 0:
            tau = cfg.coast_time_constant_s if coast else cfg.brake_time_constant_s
            return 0.0, tau * self.time_scale
        if magnitude < cfg.deadband or magnitude <= self.robot.power_offset:
            return 0.0, cfg.time_constant_s * self.time_scale
        deg_s = (magnitude - self.robot.power_offset) / self.robot.power_slope
        w_ss = math.radians(deg_s) * cfg.battery_v / cfg.nominal_v * self.gain
        return math.copysign(w_ss, power), cfg.time_constant_s * self.time_scale

    def _dc_segments(self, dt: float, w0: float) -> tuple[Segment, ...]:
        """J dw/dt = Kt/Rm * u - beta * w - Fc * sign(w), solved exactly piece by piece.

        u = power/100 * battery_v (averaged PWM). beta = Kt*Kb/Rm + fm while the windings are
        driven or shorted (brake), fm (> 0) alone when they float (coast). Static friction equals the
        Coulomb friction: at rest the shaft stays put unless the drive torque exceeds it.
        """
        cfg = self.config
        floating = self.coast and self.power == 0
        beta = cfg.viscous_friction + (0.0 if floating else cfg.kt * cfg.kb / cfg.rm)
        drive = cfg.kt / cfg.rm * self.power / 100 * cfg.battery_v * self.gain
        friction, tau = cfg.coulomb_friction, (cfg.jm + cfg.load_inertia) * self.time_scale / beta
        segments: list[Segment] = []
        t, w, phi = 0.0, w0, 0.0
        while True:
            if w == 0.0 and abs(drive) <= friction:  # stuck
                segments.append(Segment(t, dt, 0.0, 0.0, math.inf, phi))
                return tuple(segments)
            direction = math.copysign(1.0, w if w != 0.0 else drive)
            w_ss = (drive - direction * friction) / beta
            stop = math.inf if w_ss * direction >= 0.0 else t + tau * max(0.0, math.log((w - w_ss) / -w_ss))
            if stop >= dt:  # no zero crossing within the interval
                segments.append(Segment.approach(t, dt, w, w_ss, tau, phi))
                return tuple(segments)
            segment = Segment(t, stop, w_ss, w - w_ss, tau, phi)
            segments.append(segment)
            t, w, phi = stop, 0.0, float(segment.angle(stop))


def targets(motors: Sequence[Motor], powers: np.ndarray, coasts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Motor.target of each of `motors` (of one config and robot, as the NXT's ports are) at
    many powers and coast settings: arrays with a column a motor (a line a trace's snapshot),
    each motor's gain and time scale along the columns. The same operations in the same order
    on numpy's doubles, so the same values bit for bit, in one call for all the motors."""
    cfg, robot = motors[0].config, motors[0].robot
    if any(motor.config is not cfg or motor.robot is not robot for motor in motors):
        raise ValueError("targets: the motors are of more than one config")
    gain = np.array([motor.gain for motor in motors])
    time_scale = np.array([motor.time_scale for motor in motors])
    magnitude = np.abs(powers)
    stop = magnitude == 0
    idle = stop | (magnitude < cfg.deadband) | (magnitude <= robot.power_offset)
    deg_s = (magnitude - robot.power_offset) / robot.power_slope
    w_ss = np.where(idle, 0.0, np.copysign(np.radians(deg_s) * cfg.battery_v / cfg.nominal_v * gain, powers))
    stopped = np.where(coasts != 0.0, cfg.coast_time_constant_s, cfg.brake_time_constant_s)
    tau = np.where(stop, stopped, cfg.time_constant_s) * time_scale
    return w_ss, tau
