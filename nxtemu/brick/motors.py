"""The motor ports as a program sees them: motor[], nMotorEncoder[], nMotorEncoderTarget[],
nMotorRunState[], nMotorPIDSpeedCtrl[] and the firmware's settings. Each behaviour that touches
the motors first brings the drivetrain to the present; a power written is also a trace sample.
A tMotor past the NXT's three ports is a TETRIX motor, handed on to nxtemu.brick.tetrix."""

from __future__ import annotations

import copy
import math
from typing import Callable

from nxtemu.brick.drivetrain import Drivetrain
from nxtemu.brick.motor_control import POWER_LIMIT, RUN_IDLE, SPEED_REGULATED, pwm
from nxtemu.brick.tetrix import TetrixControllers
from nxtemu.brick.trace import TraceRecorder
from nxtemu.brick.trace_samples import DeferredSamples
from nxtemu.errors import NxtRuntimeError
from nxtemu.lang.intrinsics.tetrix import NXT_MOTORS
from nxtemu.numeric.values import wrap32

# waitUntilMotorStop is ROBOTC 4.x's macro `sleep(100); while (!getMotorTargetCompleted(m)) sleep(5);`
FIRST_WAIT_MS, POLL_MS = 100, 5
NEVER_MS = 24 * 3600 * 1000  # a motor that does not stop within a day holds the task that long
SYNC_MODES = {(0, 1): 1, (0, 2): 2, (1, 0): 3, (1, 2): 4, (2, 0): 5, (2, 1): 6}  # synchAB ... synchCB


class MotorPorts:
    def __init__(self, drivetrain: Drivetrain, synced_now: Callable[[], int],
                 sample: Callable[[int], None]):
        self.drivetrain = drivetrain
        self.firmware = drivetrain.firmware
        self.states = self.firmware.ports  # the firmware's record of each port (fixed tuples)
        self.nxt_motors = drivetrain.nxt_motors
        self.synced_now = synced_now  # brings the drivetrain to now; returns now in ns
        self.sample = sample  # takes the trace's sample at a time in ns
        self.tracing = False  # the brick's recorder is set (sample does nothing without one)
        # The trace's log when a command's row goes straight to it (`log_rows`), with its two
        # lists, which set_power's short path appends to (DeferredSamples.command, written out;
        # the log keeps the lists from block to block), and their length when the block's rows
        # fill it: checked where the motors bring the drivetrain to a new instant (bring_to,
        # Brick.synced_now), not at each command, so a block's rows may pass it by the commands
        # of one instant. Without such a log, rows are taken one by one (`_row`, on the long
        # path) and the lists never fill.
        self.rows: DeferredSamples | None = None
        self.row_times: list[float] | tuple = ()
        self.row_motor_times: list[float] | tuple = ()
        self.row_room = 1
        self.powers = [0, 0, 0]  # as written
        self.encoder_targets = [0, 0, 0]
        self.saturated = [False, False, False]  # the last command on each port was clamped
        self.warn: Callable[[str], None] = lambda message: None  # the brick's warnings.once
        self.tetrix: TetrixControllers | None = None  # the brick's, for tMotor >= NXT_MOTORS
        # The scheduler's inline clock (its namespace, Scheduler.resume): while the running
        # task's `_ops` is at most `_fast_ops`, now is `_now0 + _ops * _opns` in ns, what
        # `synced_now` would ask the scheduler, and before the time limit; then a motor write
        # or an encoder read brings the drivetrain to now itself as synced_now does: the
        # brick's `sync` when trace samples are due (`recorder`, the brick's), else the clock.
        # Without a scheduler, `_fast_ops` -1: synced_now always.
        self.clock: dict = {"_ops": 0, "_fast_ops": -1}
        self.recorder: TraceRecorder | None = None
        self.sync: Callable[[int], None] = lambda t_ns: None  # the brick's, with a recorder
        # The instant (the operation count and `_now0`, and its ns) the drivetrain was last
        # brought to that way: not again at the same instant, since its clock only goes
        # forward and the samples due then are taken (a control loop's reads and writes of one
        # turn come at one instant; the ns arithmetic is a good part of a call).
        self.synced_ops, self.synced_now0, self.synced_ns = -1, 0, 0
        # the powers a write applies as they are: in range of the clamp and of saturation
        self.open_limit = min(POWER_LIMIT, drivetrain.power_limit)
        # those the short path takes: none when a trace takes each command's sample itself
        # (`log_rows`), which the long path does
        self.short_limit = self.open_limit
        self.whole_pwm = self.firmware.pwm is pwm  # the NXT's step, which keeps whole percents

    def bring_to(self, ops: int, now0: int) -> None:
        """synced_now at the instant of the inline clock (see __init__): the brick's sync when
        trace samples are due, else the drivetrain's clock brought to now; first, with a
        trace, its block cut if its rows fill it."""
        now = now0 + ops * self.clock["_opns"]
        self.synced_ops, self.synced_now0, self.synced_ns = ops, now0, now
        recorder = self.recorder
        if recorder is not None:
            if len(self.row_times) >= self.row_room:
                self.rows_full()
            if recorder.next_ns <= now:
                self.sync(now)
                return
        t, d = now / 1e9, self.drivetrain
        if t > d.time:
            if d.firmware.next_event <= t:
                d.advance_to(t)
            else:
                d.time = t  # all advance_to would do

    def power(self, port: int) -> int:
        if port >= NXT_MOTORS:
            return self.tetrix.power(port)
        return self.powers[port]

    def set_power(self, port: int, power: int) -> None:
        if port >= NXT_MOTORS:
            return self.tetrix.set_power(port, power)
        d = self.drivetrain
        clock = self.clock
        ops = clock["_ops"]
        if ops <= clock["_fast_ops"]:  # synced_now by the inline clock, as in encoder
            now0 = clock["_now0"]
            if ops != self.synced_ops or now0 != self.synced_now0:
                self.bring_to(ops, now0)
            now = self.synced_ns
        else:
            now = self.synced_now()
        self.powers[port] = power
        firmware = self.firmware
        state = self.states[port]
        if (-self.short_limit <= power <= self.short_limit and firmware.next_event == math.inf
                and firmware.sync_pair is None and state.goal is None and state.pending_target is None
                and (state.running and state.regulation not in SPEED_REGULATED if power
                     else not state.running)):
            # Drivetrain.set_power and Firmware.set_power written out for the case a control
            # loop's commands take: in range (not clamped), nothing under control, an open-loop
            # move under way (or an idle motor given 0). The same effects in the same order;
            # set_pwm only when the PWM changes (it would do nothing otherwise).
            if self.saturated[port]:
                self._saturated(port, False)
            if d.time > d.motor_time:  # catch_up acts only then
                d.catch_up()
            state.command = power
            if power:
                state.direction = 1 if power > 0 else -1
                # the H-bridge's step is the identity on a whole percent in range
                value = power if type(power) is int and self.whole_pwm else firmware.pwm(power)
            else:
                value = 0
            motor = self.nxt_motors[port]
            if motor.direction * value != motor.power:
                d.set_pwm(port, value)
        else:
            clamped = d.set_power(port, power)
            if clamped != self.saturated[port]:
                self._saturated(port, clamped)
            if self.tracing:
                self._row(now, d.step_start())
            return
        if self.tracing:
            # the short path's row, the log's (see __init__): DeferredSamples.command written
            # out, at the drivetrain's time (now, brought there above), without the check of
            # the block's room (made at the next instant); the motors were caught up to now
            # above, so their step to it began at motor_from (Drivetrain.step_start)
            self.row_times.append(d.time)
            self.row_motor_times.append(d.motor_from)

    def _row(self, now: int, motor_time: float) -> None:
        """A command's trace sample at now, with where the motors' step to it began: a row of
        the log's (the block cut after it if it fills it), or the brick's sample."""
        rows = self.rows
        if rows is not None:
            rows.command(now, motor_time)
        else:
            self.sample(now)

    def log_rows(self, log: DeferredSamples | None) -> None:
        """Where the commands' rows go from now: straight to `log`, or (None) to `sample`, each
        by the long path when tracing (see __init__)."""
        self.rows = log
        if log is None:
            self.row_times, self.row_motor_times, self.row_room = (), (), 1
            self.short_limit = -1 if self.tracing else self.open_limit
        else:
            self.row_times, self.row_motor_times, self.row_room = log.times, log.motor_times, log.block
            self.short_limit = self.open_limit

    def rows_full(self) -> None:
        """The log's block has as many rows as it holds, or more (from the commands of one
        instant), and the drivetrain has not left their instant: the block cut there, as
        DeferredSamples.command cuts it, before the next instant's."""
        assert self.rows is not None
        self.rows.cut_after(round(self.drivetrain.time * 1e9))

    def _saturated(self, port: int, clamped: bool) -> None:
        """The port's flag changed: the trace's entry, if it logs one."""
        self.saturated[port] = clamped
        log = self.drivetrain.trace_log
        if log is not None:
            log.flagged()

    def encoder(self, port: int) -> int:
        if port >= NXT_MOTORS:
            return self.tetrix.encoder(port)
        d = self.drivetrain
        clock = self.clock
        ops = clock["_ops"]
        if ops <= clock["_fast_ops"]:  # synced_now by the inline clock, as in set_power
            now0 = clock["_now0"]
            if ops != self.synced_ops or now0 != self.synced_now0:
                self.bring_to(ops, now0)
        else:
            self.synced_now()
        # Drivetrain.encoder, written out: catch_up only when it would act
        if d.time > d.motor_time:
            d.catch_up()
        count = self.nxt_motors[port].encoder
        if type(count) is int:  # wrap32, written out: a control loop reads encoders at every turn
            return ((count + 0x80000000) & 0xFFFFFFFF) - 0x80000000
        return count  # float: unquantised (fidelity)

    def reset_encoder(self, port: int, value: int) -> None:
        """Any value written resets the count to 0."""
        if port >= NXT_MOTORS:
            return self.tetrix.reset_encoder(port, value)
        self.synced_now()
        self.firmware.reset_encoder(port)

    def target(self, port: int) -> int:
        if port >= NXT_MOTORS:
            raise self.tetrix.unsupported("nMotorEncoderTarget", port)
        return self.encoder_targets[port]

    def set_target(self, port: int, value: int) -> None:
        if port >= NXT_MOTORS:
            raise self.tetrix.unsupported("nMotorEncoderTarget", port)
        self.synced_now()
        self.encoder_targets[port] = value
        self.firmware.set_encoder_target(port, value)

    def run_state(self, port: int) -> int:
        if port >= NXT_MOTORS:
            return self.tetrix.run_state(port)
        self.synced_now()  # a busy wait on the run state sees the move end
        return self.firmware.run_state(port)

    def regulation(self, port: int) -> int:
        if port >= NXT_MOTORS:
            return self.tetrix.regulation(port)
        return self.firmware.ports[port].regulation  # a pragma's PIDControl shows here

    def set_regulation(self, port: int, value: int) -> None:
        if port >= NXT_MOTORS:
            return self.tetrix.set_regulation(port, value)
        self.synced_now()
        self.firmware.set_regulation(port, value)

    def float_inactive(self) -> bool:
        return self.drivetrain.float_during_inactive_pwm

    def set_float_inactive(self, value: bool) -> None:
        self.synced_now()
        self.drivetrain.float_during_inactive_pwm = bool(value)

    # the firmware's settings: read back as written, given to it at the present ---------------
    def sync_mode(self) -> int:
        return self.firmware.sync_mode

    def set_sync_mode(self, value: int) -> None:
        self.synced_now()
        self.firmware.set_sync(value)

    def turn_ratio(self) -> int:
        return self.firmware.turn_ratio

    def set_turn_ratio(self, value: int) -> None:
        self.synced_now()
        self.firmware.set_turn_ratio(value)

    def pid_interval(self) -> int:
        return self.firmware.pid_interval_ms

    def set_pid_interval(self, value: int) -> None:
        self.synced_now()
        self.firmware.set_pid_interval(value)

    def max_speed(self) -> int:
        return self.firmware.max_regulated_speed

    def set_max_speed(self, value: int) -> None:
        self.synced_now()
        self.firmware.set_max_regulated_speed(value)

    # the rest of the header's motor variables -------------------------------------------------
    def pwm_level(self, port: int) -> int:
        """motorPWMLevel: the PWM the firmware applies now, in the program's direction."""
        if port >= NXT_MOTORS:
            raise self.tetrix.unsupported("motorPWMLevel", port)
        self.synced_now()
        return int(round(self.drivetrain.applied_power(port)))

    def raw_encoder(self, port: int) -> int:
        """nMotorEncoderRaw: the count since the program started, untouched by resets."""
        if port >= NXT_MOTORS:
            raise self.tetrix.unsupported("nMotorEncoderRaw", port)
        self.synced_now()
        return wrap32(self.drivetrain.motors[port].absolute_count())

    def reflected(self, port: int) -> bool:
        if port >= NXT_MOTORS:
            return self.tetrix.reflected(port)
        return self.drivetrain.reflected(port)

    def set_reflected(self, port: int, on: bool) -> None:
        if port >= NXT_MOTORS:
            return self.tetrix.set_reflected(port, on)
        self.synced_now()
        self.drivetrain.set_reflected(port, bool(on))

    def ramping(self, port: int, *rates: int) -> None:
        self.warn("changeSpeedRampingParms: the firmware's ramping is not modelled (moves start "
                  "and stop at once)")

    # ROBOTC 4.x's motor functions, as its NXT headers map them onto the arrays ----------------
    def move_relative(self, port: int, counts: float, power: int) -> None:
        """moveMotorTarget: nMotorEncoderTarget = counts, then motor = power."""
        self.set_target(port, int(counts))
        self.set_power(port, power)

    def move_absolute(self, port: int, count: float, power: int) -> None:
        """setMotorTarget: a move to the count `count`, at |power| toward it."""
        to_go = int(count) - self.encoder(port)
        if to_go == 0:
            self.set_power(port, 0)
            return
        self.set_target(port, abs(to_go))
        self.set_power(port, int(math.copysign(abs(power), to_go)))

    def target_completed(self, port: int) -> bool:
        return self.run_state(port) == RUN_IDLE

    def running(self, port: int) -> bool:
        return self.run_state(port) != RUN_IDLE

    def reset(self, port: int) -> None:
        self.reset_encoder(port, 0)

    def set_sync(self, master: int, slave: int, ratio: int, power: int) -> None:
        """setMotorSync(master, slave, ratio, power): nSyncedMotors, nSyncedTurnRatio = ratio (the
        NXT's sense: 100 alike, 0 slave stopped, -100 opposite), motor[master] = power."""
        mode = SYNC_MODES.get((master, slave))
        if mode is None:
            raise NxtRuntimeError(f"setMotorSync: motors {master} and {slave} are not a pair of "
                                  "different ports")
        self.set_sync_mode(mode)
        self.set_turn_ratio(ratio)
        self.set_power(master, power)

    def wait_until_stopped(self, port: int) -> float:
        """How long the macro's poll waits, in ms: found by running copies of the drivetrain
        ahead (the run state, once idle, stays idle); what other tasks do meanwhile is not seen."""
        now_ns = self.synced_now()
        self.warn("waitUntilMotorStop: the wait is predicted when it starts; motor commands of "
                  "other tasks during it do not end it early or late")

        def stopped(polls: int) -> bool:
            probe = copy.deepcopy(self.drivetrain)
            probe.advance_to((now_ns + (FIRST_WAIT_MS + POLL_MS * polls) * 1_000_000) / 1e9)
            return probe.firmware.run_state(port) == RUN_IDLE

        most = (NEVER_MS - FIRST_WAIT_MS) // POLL_MS
        hi = 0
        while not stopped(hi):
            if hi >= most:
                return NEVER_MS
            hi = min(most, max(1, 2 * hi))
        lo = hi // 2 if hi > 1 else -1  # stopped(lo) is False (or lo is before the first poll)
        while hi - lo > 1:
            mid = (lo + hi) // 2
            if stopped(mid):
                hi = mid
            else:
                lo = mid
        return FIRST_WAIT_MS + POLL_MS * hi
