"""The short paths of a program's events against the general ones, bit for bit: a lone task's
wait resumed in place by the scheduler (against the queues, taken when another brick's horizon
is set), motor writes and encoder reads that read the scheduler's inline clock (against
Brick.synced_now), and a namespace that binds only the behaviours a program names."""

from __future__ import annotations

import dataclasses
import functools
import math
import struct

import pytest

from nxtemu import running
from nxtemu.api import load_source, run_program
from nxtemu.brick.brick import Brick
from nxtemu.brick.drivetrain import Drivetrain
from nxtemu.numeric import values
from nxtemu.robot.config import PAPER_ROBOT
from nxtemu.robot.world import EMPTY_WORLD
from nxtemu.vm.namespace import _slot, build_namespace
from nxtemu.vm.run_types import MS, SchedulerOptions, Task
from nxtemu.vm.scheduler import Scheduler

# The benchmark's control loop (benchmarks/bench_control_loop.py), shortened: odometry from the
# encoders, two motor commands a turn (most of them repeating the last power), a 30 ms wait.
CONTROL_LOOP = """
float x = 0; float y = 0; float theta = 0; long lastLeft = 0; long lastRight = 0;
task main()
{
    float c = 0.0275; float b = 0.135; float k = PI / 180;
    while (true) {
        long left = nMotorEncoder[motorB]; long right = nMotorEncoder[motorC];
        float dl = (left - lastLeft) * k * c; float dr = (right - lastRight) * k * c;
        lastLeft = left; lastRight = right;
        float ds = (dl + dr) / 2; float dth = (dr - dl) / b;
        x = x + ds * cos(theta + dth / 2); y = y + ds * sin(theta + dth / 2); theta = theta + dth;
        float ex = 1.0 - x; float ey = 1.0 - y;
        float heading = atan2(ey, ex) - theta;
        float v = 0.4 * sqrt(ex * ex + ey * ey); float w = 2.0 * sin(heading);
        motor[motorB] = (v - b / 2 * w) / c * 57.2957 * 0.1010 + 0.4372;
        motor[motorC] = (v + b / 2 * w) / c * 57.2957 * 0.1010 + 0.4372;
        wait1Msec(30);
    }
}
"""

# Every state a write can meet: the same power again on a running, a regulated, a reflected
# port and on one running to a target; synchronised motors (the slave's writes ignored); 0 to a
# running and to an idle motor; clamped powers; waits of 0 and of whole ms; busy waits on the
# encoder and the clock between them.
MIXED = """
#pragma config(Motor, motorA, arm, tmotorNormal, PIDControl, reversed)
long seen = 0;
task main()
{
    for (int i = 0; i < 60; i++) {
        motor[motorB] = 40; motor[motorB] = 40;
        motor[motorC] = (i % 7) * 10 - 20; motor[motorC] = (i % 7) * 10 - 20;
        if (i % 10 == 0) nMotorEncoderTarget[motorA] = 45;
        motor[motorA] = 30; motor[motorA] = 30;
        if (i == 20) { nSyncedMotors = synchBC; nSyncedTurnRatio = 50; }
        if (i == 35) nSyncedMotors = synchNone;
        if (i == 40) motor[motorB] = 150;
        if (i == 45) { motor[motorB] = 0; motor[motorB] = 0; }
        if (i % 4 == 0) wait1Msec(0); else wait1Msec(17);
        while (nMotorEncoder[motorC] < i && nPgmTime < i * 60) { seen++; }
        seen += nMotorEncoder[motorA] + nMotorEncoder[motorB];
    }
}
"""


def _general(program, time_limit_s: float, options: SchedulerOptions | None = None,
             trace_period_s: float | None = None):
    """The run by the general paths: a horizon past the limit (as another brick would set)
    makes every wait go through the queues, no inline clock makes every motor write and
    encoder read call Brick.synced_now, and a limit no power is within makes every motor
    write Drivetrain.set_power (the short path's, MotorPorts.short_limit)."""
    session = running._prepare(program, robot=PAPER_ROBOT, time_limit_s=time_limit_s,
                               options=options, seed=0, trace_period_s=trace_period_s, watch=(),
                               world=EMPTY_WORLD, buttons=(), touch=(), files=None, datalog=None)
    session.scheduler.horizon_ns = session.scheduler.limit_ns + 1_000 * MS
    session.brick.motors.clock = {"_ops": 0, "_fast_ops": -1}
    session.brick.motors.short_limit = -1.0
    outcome = session.scheduler.run(session.main)
    return running._conclude(session, outcome, 0.0)


def _same(a, b) -> None:
    assert dataclasses.replace(a, wall_time_s=0.0) == dataclasses.replace(b, wall_time_s=0.0)


@pytest.mark.parametrize("trace", [None, 0.01, 0.007])  # samples between the events, and at them
@pytest.mark.parametrize("source, seconds", [(CONTROL_LOOP, 4.0), (MIXED, 3.0)])
def test_a_run_by_the_short_paths_is_the_run_by_the_general_ones(source, seconds, trace) -> None:
    program = load_source(source, "paths.c", dialect="robotc4")
    fast = run_program(program, time_limit_s=seconds, trace_period_s=trace)
    assert fast.status in ("stopped", "finished")
    assert fast.final_pose.x != 0.0 and fast.operations > 1000
    assert (fast.trace is None) == (trace is None)
    _same(fast, _general(program, seconds, trace_period_s=trace))


@pytest.mark.parametrize("trace", [None, 0.01])
def test_the_general_run_takes_every_motor_write_by_the_drivetrain(monkeypatch, trace) -> None:
    """_general's runs are the reference of the short paths only if they take none of them:
    every motor write goes through Drivetrain.set_power."""
    from nxtemu.brick.motors import MotorPorts
    writes, general = [], []
    write, drive = MotorPorts.set_power, Drivetrain.set_power
    monkeypatch.setattr(MotorPorts, "set_power", lambda self, *args: writes.append(1) or write(self, *args))
    monkeypatch.setattr(Drivetrain, "set_power", lambda self, *args: general.append(1) or drive(self, *args))
    _general(load_source(CONTROL_LOOP, "paths.c", dialect="robotc4"), 1.0, trace_period_s=trace)
    assert len(writes) > 60 and len(general) == len(writes)


def test_the_short_paths_with_costly_operations() -> None:
    """Operations of 1 ms: a turn computes for tens of ms, and the last turns reach the time
    limit inside their operations, where reads past the inline clock's last operation take the
    scheduler's call."""
    program = load_source(MIXED, "paths.c", dialect="robotc4")
    options = SchedulerOptions(op_cost_ns=1_000_000)
    _same(run_program(program, time_limit_s=2.0, options=options),
          _general(program, 2.0, options))


def _record_run(horizon_ns: float, limit_ms: int) -> list[tuple]:
    """A task that charges operations and waits, recording what the devices see at each turn
    (the clock, the slice's end, the inline clock) and every clock step the devices follow."""
    steps: list[tuple] = []
    ns = {"_ops": 0, "_slice": 0, "_now0": 0, "_opns": 0, "_fast_ops": -1}
    scheduler: Scheduler

    def body():
        for turn in range(10_000):
            ns["_ops"] += 37 + turn % 5
            steps.append(("turn", scheduler.now_ns(), ns["_slice"], ns["_now0"], ns["_fast_ops"]))
            yield 30 if turn % 3 else 7

    scheduler = Scheduler(ns, [body], ["main"], SchedulerOptions(time_limit_ns=limit_ms * MS),
                          on_advance=lambda t: steps.append(("advance", t)))
    scheduler.horizon_ns = horizon_ns
    outcome = scheduler.run(0)
    steps.append(("end", outcome.status, outcome.end_ns, scheduler.seq, ns["_ops"]))
    return steps


@pytest.mark.parametrize("limit_ms", [1_500, 1_510])  # reached in a turn's operations, in a wait
def test_a_lone_wait_resumes_as_the_queues_would_with_one_clock_step(limit_ms) -> None:
    """The last waits come within budget_ops of the limit, where the slice is asked again."""
    fast = _record_run(math.inf, limit_ms)
    general = _record_run((limit_ms + 1_000) * MS, limit_ms)
    assert [s for s in fast if s[0] != "advance"] == [s for s in general if s[0] != "advance"]
    # the devices follow the clock to the same instants; the short path skips the step to
    # the end of each turn's operations, which the wake-up follows at once
    fast_steps = [s[1] for s in fast if s[0] == "advance"]
    general_steps = [s[1] for s in general if s[0] == "advance"]
    assert set(fast_steps) <= set(general_steps) and fast_steps[-1] == general_steps[-1]
    turns = sum(1 for s in fast if s[0] == "turn")
    assert turns > 50 and len(general_steps) > len(fast_steps) + turns // 2


def test_a_task_suspended_in_its_turn_is_not_resumed_in_place() -> None:
    ns = {"_ops": 0, "_slice": 0}
    runs: list[int] = []

    def body():
        runs.append(scheduler.clock_ns)
        ns["_ops"] += 10
        task.suspended = True
        yield 30

    scheduler = Scheduler(ns, [body], ["main"], SchedulerOptions(time_limit_ns=200 * MS))
    task = Task(0, "main", body())
    scheduler.tasks[0] = task
    assert scheduler.resume(task, scheduler.deadline()) is None
    assert runs == [0] and scheduler.clock_ns == 10 * 10_000 and not scheduler.sleeping


def test_a_program_binds_only_the_behaviours_it_names() -> None:
    program = load_source(CONTROL_LOOP, "paths.c", dialect="robotc4")
    names = program.compiled.names
    assert {"_rd_nMotorEncoder", "_wr_motor", "_bi_wait_ms", "t_main"} <= names
    brick = Brick(Drivetrain())
    full, used = build_namespace(brick), build_namespace(brick, names)
    bound = {name for name in full if name.startswith(("_rd_", "_wr_", "_bi_"))}
    assert {name for name in used if name.startswith(("_rd_", "_wr_", "_bi_"))} == bound & names
    assert all(_behaviour(used[name]) == _behaviour(full[name]) for name in bound & names)
    assert len(bound) > 300 and len(bound & names) == 3  # the rest left unbound


def _behaviour(bound) -> tuple:
    """A bound behaviour as its function and first argument (partials of two builds differ)."""
    if isinstance(bound, functools.partial):
        return bound.func, bound.args
    return bound, ()


def _bits(x: float) -> bytes:
    return struct.pack("<d", x)


def test_the_namespace_slot_rounds_as_values_f32() -> None:
    slot = _slot()
    tiny = 2.0 ** -149  # the least float32 subnormal
    cases = [0.1, -0.0, 1e39, -1e39, 3.4028235e38, 3.4028236e38, tiny, tiny / 2, tiny * 0.75,
             1.0000000596046448, 1.0000001788139343, math.inf, -math.inf, 7, -(2 ** 40) - 1, True]
    for x in cases:
        slot[0] = x
        assert _bits(slot[0]) == _bits(values.f32(x)), x
    slot[0] = math.nan
    assert math.isnan(slot[0])
