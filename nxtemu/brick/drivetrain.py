"""The NXT's three motors and the robot they move, advanced together on the VM's clock.

The scheduler calls `advance_to(now)` at every program event, before it reads an encoder or
changes a power. Between two events the PWM changes only at the firmware's own instants
(nxtemu.brick.firmware: its ticks and the instants moves reach their targets); `advance_to`
stops at each of them, so the powers are constant over every piece and each piece is integrated
exactly. The motors themselves follow lazily: they are brought to the present only when
something reads or changes them, so a busy wait on nMotorRunState costs a comparison, and with
no motor under control an interval is one piece. The pose follows lazily too: a power change
only records the piece that ends there, and the pieces are integrated when something reads the
pose (a sensor, the walls, a trace's block, the end), many at once in numpy
(nxtemu.robot.plant_batch); encoders and clocks never need it.

The program's side of a port (`set_power`, `encoder`, ...) is in its own view: a port
configured `reversed` has its power and counts negated here, once.
"""

from __future__ import annotations

from typing import Iterable

import numpy as np

from nxtemu.brick.drivetrain_trace import TraceView
from nxtemu.brick.fidelity import FULL, Fidelity
from nxtemu.brick.firmware import Firmware
from nxtemu.brick.motor_control import POWER_LIMIT, motor_pragmas
from nxtemu.brick.trace_samples import DeferredSamples, Snapshot
from nxtemu.robot.collision import WallGuard
from nxtemu.robot.config import PAPER_ROBOT, PORTS, RobotConfig, WheelConfig
from nxtemu.robot.motor import SETTLED_RAD, Motor, Segment, SpeedProfile
from nxtemu.robot.plant import DiffDrive
from nxtemu.robot.plant_batch import FIELDS, advance_pieces, as_table
from nxtemu.robot.pose import Pose

# Pieces integrated one by one up to this many (numpy's fixed cost is more than a few pieces'
# arithmetic), in a batch beyond; and at most this many held, so memory stays bounded.
SCALAR_PIECES = 4
MAX_PENDING = 4096


class Drivetrain(TraceView):
    """Motors A, B, C (ports 0-2), the firmware that drives them, and the differential-drive
    plant of the two wheel motors.

    The firmware (default: the NXT's, with the fidelity's PWM step) and the wall guard (default:
    none, an open floor; nxtemu.robot.collision) are given when it is built.
    """

    def __init__(self, robot: RobotConfig = PAPER_ROBOT, pose: Pose = Pose(0.0, 0.0, 0.0), *,
                 fidelity: Fidelity = FULL, firmware: Firmware | None = None,
                 walls: WallGuard | None = None):
        self.robot = robot
        # nxtemu.brick.fidelity: without saturation the power is applied as it is; unquantised
        # encoders read exact degrees
        self.power_limit = fidelity.power_limit
        self.time = 0.0  # s
        self.left_port = PORTS.index(robot.left_motor)
        self.right_port = PORTS.index(robot.right_motor)
        noise = robot.disturbances
        # Independent streams, so enabling one disturbance does not change the draws of another;
        # made only for the disturbances that draw (seeding them costs more than a short run)
        streams: list[np.random.Generator | None] = [None] * (len(PORTS) + 1)
        if noise.encoder_noise_counts > 0 or noise.slip_std != 0.0:
            seeds = np.random.SeedSequence(noise.seed).spawn(len(PORTS) + 1)
            streams = [np.random.default_rng(s) for s in seeds]
        gains, wheels = [1.0] * len(PORTS), [WheelConfig()] * len(PORTS)
        gains[self.left_port] = 1.0 - noise.mismatch
        gains[self.right_port] = 1.0 + noise.mismatch
        wheels[self.left_port], wheels[self.right_port] = robot.left_wheel, robot.right_wheel
        self._motors = tuple(Motor(robot, gain=g, rng=r, quantised=fidelity.encoder_quantisation, wheel=w)
                             for g, r, w in zip(gains, streams, wheels))
        self.nxt_motors = self._motors  # not brought to the present: for callers that catch up
        self._slip_rng = streams[-1]
        # more shafts than the NXT's ports: the TETRIX motors (nxtemu.brick.tetrix); the wheels
        # are two of the NXT's motors or two of these
        self._shafts: list[Motor] = []
        self._wheels = (self._motors[self.left_port], self._motors[self.right_port])
        self.plant = DiffDrive(robot, pose)
        mean_slip = (noise.slip, noise.slip)  # the slip and ground gains of every piece without draws
        self._mean_slip = (mean_slip, self.plant.ground_gains(mean_slip))
        self.walls = walls
        if walls is not None:
            walls.check_start(pose)
        self._plant_time = 0.0
        self._plant_speeds = (0.0, 0.0)  # the wheel motors' speeds at _plant_time
        # pieces recorded up to _plant_time and not yet integrated (a row of plant_batch.FIELDS
        # each): the pose is worked out only when something reads it
        self._pending: list[tuple[float, ...]] = []
        # the points of the trace's snapshots taken meanwhile, each with the number of pieces its
        # pose follows (filled in place)
        self._waiting: list[tuple[int, list[float]]] = []
        self.motor_time = 0.0  # s, the time the motors have been brought to (<= self.time)
        self.motor_from = 0.0  # s, where they were brought from then (their last step began)
        self._clamp_count = 0
        self._snapshot: Snapshot | None = None  # the trace's, while nothing has changed
        self._point: list[float] | None = None  # the last snapshot's point, while nothing has moved
        self.trace_log: DeferredSamples | None = None  # a trace's log: told of every change of a law
        # the firmware acts at one of its instants, one the clock had not reached (a sample there
        # sees it: advance_to)
        self.acting = False
        self.firmware = firmware if firmware is not None else Firmware(fidelity.pwm)
        self.firmware.attach(self._motors, self)

    # the program's side ---------------------------------------------------------------------------
    def apply_pragmas(self, pragmas: Iterable) -> None:
        """The program's `#pragma config(Motor, ...)` lines, before it starts: PIDControl or
        openLoop sets the port's regulation (mtrNoReg without either), reversed its direction."""
        for port, config in motor_pragmas(pragmas).items():
            if config.regulation is not None:
                self.firmware.ports[port].regulation = config.regulation
            self._motors[port].direction = -1 if config.reversed else 1
        self._point = None
        self._law_changed()

    def reflected(self, port: int) -> bool:
        return self._motors[port].direction == -1

    def set_reflected(self, port: int, on: bool) -> None:
        """bMotorReflected[port]: the port's direction, as `reversed` sets it; changed while
        the motor runs, its power and count are negated from now."""
        motor = self._motors[port]
        direction = -1 if on else 1
        if direction != motor.direction:
            self.catch_up()
            self._sync_plant()
            motor.direction = direction
            motor.command(-motor.power)
            self._point = None
            self._law_changed()

    def set_power(self, port: int, power: float) -> bool:
        """motor[port] = power, clamped to the limit, from the current time on (see
        Firmware.set_power); True when it was over +-100."""
        clamped = power > POWER_LIMIT or power < -POWER_LIMIT  # also when saturation is off
        self._clamp_count += clamped
        limit = self.power_limit  # max(-limit, min(limit, power)) without the calls
        self.firmware.set_power(port, limit if power > limit else -limit if power < -limit else power)
        return clamped

    @property
    def motors(self) -> tuple[Motor, ...]:
        """The three motors, brought to the present (they follow the clock lazily)."""
        self.catch_up()
        return self._motors

    def applied_power(self, port: int) -> float:
        """The PWM driving the port now, in the program's direction."""
        motor = self._motors[port]
        return motor.direction * motor.power

    def encoder(self, port: int) -> int | float:
        self.catch_up()
        return self._motors[port].encoder

    def reset_encoder(self, port: int) -> None:
        """The port's count restarts at 0 here (the firmware's nMotorEncoder[] = any value)."""
        self.catch_up()
        self._motors[port].reset_encoder()
        self._point = None
        self._law_changed()

    def wheel_speed(self, port: int) -> float:
        """The motor shaft's speed [rad/s] (the wheel's, for the paper's direct drive), in the
        program's direction."""
        self.catch_up()
        motor = self._motors[port]
        return motor.direction * motor.speed

    @property
    def pose(self) -> Pose:
        self.bring_to_present()
        return self.plant.pose

    def bring_to_present(self) -> None:
        """The motors and the plant brought to self.time (they follow it lazily), the pose
        worked out."""
        self.catch_up()
        self._sync_plant()
        self.settle_plant()

    @property
    def clamp_count(self) -> int:
        """How many motor commands were clamped to +-100, on all ports."""
        return self._clamp_count

    @property
    def float_during_inactive_pwm(self) -> bool:
        """bFloatDuringInactiveMotorPWM: True coasts at power 0, False brakes."""
        return self._motors[0].coast

    @float_during_inactive_pwm.setter
    def float_during_inactive_pwm(self, coast: bool) -> None:
        self.catch_up()
        self._sync_plant()
        for motor in self._motors:
            motor.coast = coast
        self._law_changed()

    # time -----------------------------------------------------------------------------------------
    def advance_to(self, t: float) -> None:
        """Move the clock to t [s], through the firmware's instants; the motors follow when next
        read or changed.

        Each piece of constant power is recorded for the plant when a power changes and
        integrated (exactly, from the speeds it started with) when the pose is read.
        """
        if t < self.time:
            raise ValueError(f"time goes backwards: {t} s after {self.time} s")
        firmware = self.firmware
        reached = self.time  # where the clock was: the trace's samples up to there were taken
        while firmware.next_event <= t:
            self.time = firmware.next_event
            self.catch_up()
            # at an instant the clock had reached (the firmware's first tick put at a command's
            # instant), the firmware acts after the samples there, as a command does
            self.acting = self.time > reached
            firmware.act()
            self.acting = False
        self.time = t

    def catch_up(self) -> None:
        """Advance the motors to self.time at their present PWMs (constant since they were
        last caught up: every change of a PWM catches up first)."""
        dt = self.time - self.motor_time
        if dt > 0.0:
            m0, m1, m2 = self._motors  # the loop unrolled: this runs at most events
            m0.advance(dt)
            m1.advance(dt)
            m2.advance(dt)
            if self._shafts:
                for motor in self._shafts:
                    motor.advance(dt)
            self.motor_from = self.motor_time
            self.motor_time = self.time

    def set_pwm(self, port: int, value: float) -> None:
        """Drive the port at `value` (program's direction) from now; the plant first catches
        up on the constant-power piece that ends here."""
        motor = self._motors[port]
        physical = motor.direction * value
        if physical != motor.power:
            self.catch_up()
            self._sync_plant()
            motor.command(physical)
            self._snapshot = None  # _law_changed, written out (this runs at every power change)
            if self.trace_log is not None:
                self.trace_log.changed()

    # shafts beyond the NXT's ports ------------------------------------------------------------------
    def add_shaft(self, motor: Motor, wheel: str | None = None) -> int:
        """Another motor shaft, before the run starts (nxtemu.brick.tetrix); `wheel` "left" or
        "right" makes it drive that wheel instead of the NXT motor the robot config names.
        Returns its number for `drive_shaft` and `shaft`."""
        self._shafts.append(motor)
        if wheel is not None:
            left, right = self._wheels
            self._wheels = (motor, right) if wheel == "left" else (left, motor)
        return len(self._shafts) - 1

    def shaft(self, index: int) -> Motor:
        """An added shaft, brought to the present."""
        self.catch_up()
        return self._shafts[index]

    def drive_shaft(self, index: int, power: float) -> None:
        """Drive an added shaft at `power` (as applied, -100..100) from now."""
        motor = self._shafts[index]
        if power != motor.power:
            self.catch_up()
            self._sync_plant()
            motor.command(power)
            self._law_changed()

    def wheel_shafts(self) -> tuple[Motor, Motor]:
        """The left and right wheels' motors, brought to the present."""
        self.catch_up()
        return self._wheels

    # the plant ------------------------------------------------------------------------------------
    def _sync_plant(self) -> None:
        """The piece of constant power that ends now, recorded for the pose (`settle_plant`);
        integrated at once with walls (which may stop the robot within it) or DC motors (whose
        profiles have several segments). The slip is drawn here, a draw a piece, in order."""
        dt = self.time - self._plant_time
        if dt <= 0.0:
            return
        left, right = self._wheels
        if self.robot.disturbances.slip_std == 0.0:
            slip, (gain_l, gain_r) = self._mean_slip
        else:
            slip = self._slip()
            gain_l, gain_r = self.plant.ground_gains(slip)
        if self.walls is None and left.config.model != "dc" and right.config.model != "dc":
            self._pending.append((dt, *_approach(left, self._plant_speeds[0]), gain_l,
                                  *_approach(right, self._plant_speeds[1]), gain_r, *slip))
            if len(self._pending) >= MAX_PENDING:
                self.settle_plant()
        else:
            self.settle_plant()
            speed_l, speed_r = self._plant_speeds
            piece = (dt, left.profile(dt, speed_l), right.profile(dt, speed_r), slip)
            if self.walls is None:
                self.plant.advance(*piece)
            else:
                self.walls.advance(self.plant, *piece)
        self._plant_time = self.time
        self._plant_speeds = (left.speed, right.speed)

    def settle_plant(self) -> None:
        """The recorded pieces integrated, the pose brought to _plant_time (the trace's
        snapshots' poses with it), without cutting a piece here: a few one by one
        (DiffDrive.advance: numpy costs more than it saves on short lists, as when a program
        reads a sensor every few ms), more in one batch (nxtemu.robot.plant_batch), the same
        arithmetic. The trace asks it before it evaluates a block."""
        pending = self._pending
        if not pending:
            return
        plant = self.plant
        if len(pending) <= SCALAR_PIECES:
            poses = [plant.advance(dt, _profile(dt, w_l, a_l, tau_l), _profile(dt, w_r, a_r, tau_r),
                                   (slip_l, slip_r))
                     for dt, w_l, a_l, tau_l, _, w_r, a_r, tau_r, _, slip_l, slip_r in pending]
        else:
            poses = advance_pieces(plant.pose, as_table(pending, FIELDS), self.robot.wheel_radius,
                                   self.robot.axle_length).tolist()
            plant.pose = Pose(*poses[-1])
        for count, point in self._waiting:  # their poses, where the plant was when they were taken
            point[2:5] = poses[count - 1]
        self._pending, self._waiting = [], []

    def _slip(self) -> tuple[float, float]:
        """This interval's slip of each wheel: the mean, varied by a seeded draw when asked."""
        noise = self.robot.disturbances
        if noise.slip_std == 0.0:
            return noise.slip, noise.slip
        left, right = np.clip(noise.slip + noise.slip_std * self._slip_rng.standard_normal(2), 0.0, 1.0)
        return float(left), float(right)


def _approach(motor: Motor, w0: float) -> tuple[float, float, float]:
    """(w_ss, a, tau) of the first-order motor's segment from speed w0 at its present power
    (Motor.profile's Segment.approach, without building it)."""
    w_ss, tau = motor.steady()
    a = w0 - w_ss
    return w_ss, 0.0 if abs(a) * tau < SETTLED_RAD else a, tau


def _profile(dt: float, w_ss: float, a: float, tau: float) -> SpeedProfile:
    """A recorded piece's profile of one wheel, as Motor.profile built it."""
    return SpeedProfile((Segment(0.0, dt, w_ss, a, tau, 0.0),))
