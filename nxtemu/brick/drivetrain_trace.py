"""The drivetrain as a trace sees it: snapshots of its state with the laws it follows from there
(nxtemu.brick.trace_samples evaluates a trace's samples from them), and the log it tells of
every change of a law. A mixin of nxtemu.brick.drivetrain.Drivetrain, whose state it reads."""

from __future__ import annotations

import struct
from typing import TYPE_CHECKING

import numpy as np

from nxtemu.brick.trace_samples import DIRECTIONS, PORT_FIELDS, SPEEDS, DeferredSamples, Snapshot
from nxtemu.robot.motor import SETTLED_RAD, targets
from nxtemu.robot.plant_batch import as_table
from nxtemu.robot.pose import Pose

if TYPE_CHECKING:
    from nxtemu.robot.collision import WallGuard
    from nxtemu.robot.config import RobotConfig
    from nxtemu.robot.motor import Motor
    from nxtemu.robot.plant import DiffDrive


class TraceView:
    """Drivetrain's trace side (its attributes are the Drivetrain's)."""

    _motors: tuple[Motor, ...]
    _wheels: tuple[Motor, Motor]
    _shafts: list[Motor]
    _snapshot: Snapshot | None
    _point: list[float] | None
    _pending: list[tuple[float, ...]]
    _waiting: list[tuple[int, list[float]]]
    _plant_time: float
    _plant_speeds: tuple[float, float]
    robot: RobotConfig
    walls: WallGuard | None
    plant: DiffDrive
    time: float
    motor_time: float
    motor_from: float
    trace_log: DeferredSamples | None

    @property
    def closed_form(self) -> bool:
        """Whether a trace may take its samples from snapshots (nxtemu.brick.trace_samples):
        first-order motors, no encoder noise or random slip (drawn per piece), no walls (which
        can stop the robot within a piece). Otherwise it brings the drivetrain to each sample."""
        noise = self.robot.disturbances
        return (self.walls is None and noise.slip_std == 0.0 and noise.encoder_noise_counts == 0
                and all(motor.config.model != "dc" for motor in (*self._motors, *self._shafts)))

    def _law_changed(self) -> None:
        """A law the motors follow changed here: a new snapshot from now on, and the trace's
        entry for it."""
        self._snapshot = None
        if self.trace_log is not None:
            self.trace_log.changed()

    def step_start(self) -> float:
        """Where the motors' step to the drivetrain's time began: their last step's start if
        they were brought to it, else their time (the next step starts there). A sample there
        shows what a motor brought to it would: a transient dropped only if that step began
        after it had settled (Motor.advance)."""
        return self.motor_from if self.motor_time == self.time else self.motor_time

    def snapshot(self) -> Snapshot:
        """What a sample now or later (up to the firmware's next instant) is evaluated from,
        without bringing the motors or the plant to it (so a trace does not change where the
        run's pieces begin): the motors' and the plant's state where they were last brought,
        with what their laws follow from (`laws`). It stays the same object until a law
        changes (a PWM, a direction, coasting; an encoder's zero), since bringing a motor or
        the plant forward only moves it along its law.

        Its pose is filled in when the plant is integrated, if pieces are pending (so that
        tracing does not integrate at every power change). A change at the instant of the last
        snapshot, with nothing brought forward since (the second of two commands in a turn),
        shares its point, which the plant fills in place."""
        snap = self._snapshot
        if snap is not None:
            return snap
        # none yet, a law changed, or an encoder was reset: a new one, made here (this runs at
        # most law changes: one call, and Snapshot has no __init__ to call)
        m0, m1, m2 = self._motors
        point = self._point
        if point is None or point[0] != self.motor_time or point[1] != self._plant_time:
            # unpacked first: a list display with a starred item appends each item after it
            # one by one
            x, y, theta = self.plant.pose
            speed_l, speed_r = self._plant_speeds
            point = self._point = [
                self.motor_time, self._plant_time, x, y, theta, speed_l, speed_r,
                m0.angle, m0.speed, m0.direction, m0._zero, m0.encoder_offset,
                m1.angle, m1.speed, m1.direction, m1._zero, m1.encoder_offset,
                m2.angle, m2.speed, m2.direction, m2._zero, m2.encoder_offset]
            if self._pending:
                self._waiting.append((len(self._pending), point))
        snap = self._snapshot = Snapshot()
        snap.point = point
        snap.inputs = (m0.power, m1.power, m2.power, m0.coast, m1.coast, m2.coast)
        if self._shafts:  # a wheel may be an added shaft: the wheels' own
            left, right = self._wheels
            snap.inputs += (left.power, left.coast, right.power, right.coast)
        return snap

    def pose_here(self, t: float) -> Pose | None:
        """The pose at t, if the plant has been brought to t (as it is at the end of a run,
        its pose read)."""
        self.settle_plant()
        return self.plant.pose if self._plant_time == t else None

    def laws(self, snaps: list[Snapshot], points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Each snapshot's speed laws from its point on (`points`, a row each), a row of
        (w_ss, a, tau) of w_ss + a exp(-t / tau) for each port, then for the left and the right
        wheel: a = 0 once settled (Segment.approach), the wheels' in ground terms from the
        speeds the plant started its piece with (DiffDrive.advance), the targets at each
        snapshot's powers (nxtemu.robot.motor.targets). Also each port's applied
        power as the trace shows it, its direction times its power, a row a snapshot:
        integers unless a port's power is a float (as Python's product would be)."""
        ports = len(self._motors)
        rows = [snap.inputs for snap in snaps]  # powers, then coasts, a port each (then the wheels')
        try:  # whole powers, as a program's are: packed as integers, at a third of doubles' cost
            inputs = as_table(rows, len(rows[0]), np.int64)
        except struct.error:  # a power with a fraction (a shaft's, a regulated one)
            inputs = as_table(rows, len(rows[0]))
        powers = inputs[:, :ports]
        if powers.dtype != np.int64 and all(type(power) is int for row in rows for power in row[:ports]):
            powers = powers.astype(np.int64)  # the ports' are whole: a shaft's was not
        powers = points[:, DIRECTIONS::PORT_FIELDS].astype(powers.dtype) * powers
        # the targets at each snapshot's powers: the ports' in one call, then the wheels' (the
        # shafts' own powers when a wheel may be a shaft, else two of the ports')
        w_ss, tau = np.empty((2, len(snaps), ports + 2))
        w_ss[:, :ports], tau[:, :ports] = targets(self._motors, inputs[:, :ports], inputs[:, ports:2 * ports])
        for k, motor in enumerate(self._wheels):
            if self._shafts:
                power = 2 * ports + 2 * k
                w_ss[:, ports + k:ports + k + 1], tau[:, ports + k:ports + k + 1] = targets(
                    (motor,), inputs[:, power:power + 1], inputs[:, power + 1:power + 2])
            else:
                port = self._motors.index(motor)
                w_ss[:, ports + k], tau[:, ports + k] = w_ss[:, port], tau[:, port]
        a = np.concatenate((points[:, SPEEDS::PORT_FIELDS], points[:, 5:7]), axis=1) - w_ss
        gains = np.array((1.0,) * len(self._motors) + self.plant.ground_gains(self._slip()))
        laws = np.empty((len(snaps), 3 * (ports + 2)))
        laws[:, 0::3], laws[:, 1::3], laws[:, 2::3] = gains * w_ss, gains * a, tau
        laws[:, 1::3][np.abs(a) * tau < SETTLED_RAD] = 0.0
        return laws, powers
