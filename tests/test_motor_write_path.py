"""MotorPorts.set_power and encoder take a short path for the commands a control loop gives
(in range, nothing under control, an open-loop move under way), and read the scheduler's
inline clock while a task runs; these check those paths against the general ones,
Drivetrain.set_power and Drivetrain.encoder, bit for bit, command by command."""

from __future__ import annotations

import pytest

from nxtemu.brick.drivetrain import Drivetrain
from nxtemu.brick.motor_control import REG_SPEED
from nxtemu.brick.motors import MotorPorts
from nxtemu.lang.intrinsics.tetrix import NXT_MOTORS
from nxtemu.vm.run_types import MS

# (ms, port, power): repeats of a power (most of a control loop's writes), a change, 0 to a
# running and to an idle motor, floats, out of range (clamped), a negative power
SCRIPT = [(0, 1, 30), (3, 1, 30), (5, 2, 30), (9, 1, 31), (12, 1, 31), (30, 2, 0), (31, 2, 0),
          (40, 0, 0), (45, 1, -20), (46, 1, -20.0), (60, 1, 150), (61, 1, 150), (70, 2, 7.5),
          (75, 2, 7.5), (90, 1, 0), (91, 1, 0), (100, 2, -100), (130, 2, -101), (131, 1, 12)]


def states(d: Drivetrain) -> tuple:
    """Everything a command can change, read without bringing the motors to the present."""
    motors = tuple((m.angle, m.speed, m.power, m.direction, m.encoder) for m in d.nxt_motors)
    f = d.firmware
    return (d.time, d.motor_time, d.clamp_count, motors, f.ports, f.next_event, f.sync_mode)


def clocked(d: Drivetrain, clock: list[int]):
    def synced_now() -> int:
        t = clock[0] / 1e9
        if t > d.time:
            d.advance_to(t)
        return clock[0]
    return synced_now


class Log:
    """A trace's log as the motor ports see it (DeferredSamples): its rows' lists, which the short
    path appends to, and `command`, the long path's row."""

    def __init__(self) -> None:
        self.times: list[float] = []
        self.motor_times: list[float] = []
        self.block = 1000

    def command(self, t_ns: int, motor_time: float) -> None:
        self.times.append(t_ns / 1e9)
        self.motor_times.append(motor_time)


@pytest.mark.parametrize("setup", ["plain", "reflected", "regulated", "synced", "target"])
def test_the_short_paths_match_the_general_ones_bit_for_bit(setup):
    """Also each command's trace row: the drivetrain's time and where the motors' step to it
    began, the same on both paths."""
    fast, general = Drivetrain(), Drivetrain()
    clock = [0]
    ports = MotorPorts(fast, clocked(fast, clock), lambda t_ns: None)
    log = Log()
    ports.tracing = True
    ports.log_rows(log)  # type: ignore[arg-type]
    for d in (fast, general):
        if setup == "reflected":
            d.set_reflected(1, True)
        elif setup == "regulated":
            d.firmware.set_regulation(2, REG_SPEED)
        elif setup == "synced":
            d.firmware.set_sync(4)  # synchBC: C follows B
        elif setup == "target":
            d.firmware.set_encoder_target(1, 20)
    saturated = [False] * NXT_MOTORS
    for ms, port, power in SCRIPT:
        clock[0] = ms * 1_000_000 + 12_345
        ports.set_power(port, power)
        clocked(general, clock)()
        saturated[port] = general.set_power(port, power)
        assert states(fast) == states(general), (ms, port, power)
        assert (log.times[-1], log.motor_times[-1]) == (general.time, general.step_start())
        assert ports.saturated == saturated
        assert ports.powers[port] == power and type(ports.powers[port]) is type(power)
        clock[0] += 250_000
        read = ports.encoder(port)
        clocked(general, clock)()
        assert read == general.encoder(port)
        assert states(fast) == states(general), (ms, port, "encoder")
    assert log.times == [(ms * 1_000_000 + 12_345) / 1e9 for ms, _, _ in SCRIPT]


def test_a_trace_that_takes_each_sample_itself_takes_one_at_each_command():
    """Without a log for the rows (a trace reading watched values at each sample), each command
    takes the long path, which takes its sample: the same states as the general path's."""
    fast, general = Drivetrain(), Drivetrain()
    clock = [0]
    ports = MotorPorts(fast, clocked(fast, clock), lambda t_ns: None)
    samples: list[int] = []
    ports.sample, ports.tracing = samples.append, True
    ports.log_rows(None)
    for ms, port, power in SCRIPT:
        clock[0] = ms * 1_000_000 + 12_345
        ports.set_power(port, power)
        clocked(general, clock)()
        general.set_power(port, power)
        assert states(fast) == states(general), (ms, port, power)
    assert samples == [ms * 1_000_000 + 12_345 for ms, _, _ in SCRIPT]


@pytest.mark.parametrize("setup", ["plain", "reflected", "regulated", "synced", "target"])
def test_writes_and_reads_by_the_inline_clock_match_the_drivetrains_own(setup) -> None:
    """MotorPorts reading the scheduler's inline clock (as a running task has it: `_now0`,
    `_ops`, `_opns`), a read and two writes at each instant (the later ones find the drivetrain
    there already), against Drivetrain.advance_to, set_power and encoder."""
    fast, general = Drivetrain(), Drivetrain()

    def unused() -> int:
        raise AssertionError("the inline clock is open: synced_now is not asked")

    ports = MotorPorts(fast, unused, lambda t_ns: None)
    for d in (fast, general):
        if setup == "reflected":
            d.set_reflected(1, True)
        elif setup == "regulated":
            d.firmware.set_regulation(2, REG_SPEED)
        elif setup == "synced":
            d.firmware.set_sync(4)
        elif setup == "target":
            d.firmware.set_encoder_target(1, 20)
    saturated = [False] * NXT_MOTORS
    for step, (ms, port, power) in enumerate(SCRIPT):
        ops = 1_000 + 37 * (step // 2)  # a resume at each command: counts repeat, _now0 not
        now = ms * MS + 12_345
        ports.clock = {"_ops": ops, "_fast_ops": ops + 10, "_now0": now - ops * 250, "_opns": 250}
        read = ports.encoder(port)
        ports.set_power(port, power)
        ports.set_power(port, power)
        general.advance_to(now / 1e9)
        assert read == general.encoder(port)
        saturated[port] = general.set_power(port, power)
        general.set_power(port, power)
        assert states(fast) == states(general), (ms, port, power)
        assert ports.saturated == saturated
