"""Traces taken from drivetrain snapshots (nxtemu.brick.trace_samples): the same rows as bringing
the drivetrain to every sample, to round-off, and a traced run's own results exactly the
untraced run's."""

import math
from dataclasses import replace

import numpy as np
import pytest

from nxtemu.brick.drivetrain import Drivetrain
from nxtemu.brick.fidelity import FULL
from nxtemu.brick.trace import Trace, column_names
from nxtemu.brick.trace_samples import BLOCK, DeferredSamples
from nxtemu.robot.config import PAPER_ROBOT
from nxtemu.robot.motor import Motor
from nxtemu.robot.plant import DiffDrive
from nxtemu.robot.plant_samples import _chain, _quadrature, port_columns, poses
from nxtemu.robot.pose import Pose
from nxtemu.vm.run_types import SchedulerOptions

# Odometry on the encoders, motor writes every 30 ms (most of them the power already applied),
# an encoder reset, a power over 100 then one at it, waits of 30 and 37 ms, a brake to rest
# and a switch to coasting.
PROGRAM = """
float x = 0;
long lastLeft = 0;
task main()
{
    for (int i = 0; i < 120; i++) {
        long left = nMotorEncoder[motorB];
        x = x + (left - lastLeft) * 0.0005;
        lastLeft = left;
        motor[motorB] = 40 + (i / 10) * 5;
        motor[motorC] = i < 60 ? 60 : 150 - i;
        if (i == 50) nMotorEncoder[motorC] = 0;
        if (i == 70) motor[motorC] = 150;
        wait1Msec(i % 7 == 0 ? 37 : 30);
    }
    motor[motorB] = 0;
    motor[motorC] = 0;
    wait1Msec(2000);
    bFloatDuringInactiveMotorPWM = true;
    wait1Msec(100);
}
"""
EXACT = ("t", "power_A", "power_B", "power_C", "encoder_A", "encoder_B", "encoder_C",
         "saturated_A", "saturated_B", "saturated_C")


def stepwise(monkeypatch, run):
    """`run()` with the drivetrain brought to every sample, as without a closed form."""
    with monkeypatch.context() as patch:
        patch.setattr(Drivetrain, "closed_form", property(lambda self: False))
        return run()


def assert_stepwise(a, b, exact=EXACT):
    """A trace's columns `a` against the stepwise trace's `b` (Trace.arrays): the `exact` ones
    equal, the pose and the speeds to round-off of a different order of the same sums (the
    CSV shows 9 digits)."""
    for key in exact:
        assert np.array_equal(a[key], b[key]), key
    for key in ("x", "y", "theta", "speed_A", "speed_B", "speed_C"):
        assert a[key] == pytest.approx(b[key], rel=1e-12, abs=1e-13), key


@pytest.mark.parametrize("read", [{}, {"watch": ("x",)}, {"timeline": True}],
                         ids=["implied", "watched", "timeline"])
def test_a_trace_from_snapshots_is_the_stepwise_trace_to_round_off(run_robotc, monkeypatch, read):
    # without anything read at each sample the periodic samples are implied by the period
    # (nxtemu.brick.trace_samples); a watched variable or a replay's timeline makes each a row
    def run():
        return run_robotc(PROGRAM, time_limit_s=8, trace_period_s=0.01, **read)
    fast, slow = run().trace, stepwise(monkeypatch, run).trace
    assert fast.columns == slow.columns and len(fast) == len(slow) > 700
    assert [c.typecode for c in fast._data] == [c.typecode for c in slow._data]
    a, b = fast.arrays(), slow.arrays()
    assert_stepwise(a, b, EXACT + (("x (program)",) if "watch" in read else ()))
    # once settled, a motor at rest reads exactly 0 both ways
    assert a["speed_B"][-1] == b["speed_B"][-1] == 0.0 and a["speed_C"][-1] == 0.0
    assert fast.rows[-1][:4] == pytest.approx(slow.rows[-1][:4], abs=1e-13)
    # the last 100 ms, coasting at rest after the brake: nothing moves, as stepwise
    rest = a["t"] > a["t"][-1] - 0.095
    assert rest.sum() == 11
    for key in ("x", "y", "theta", "speed_B", "speed_C", "encoder_B", "encoder_C"):
        assert (a[key][rest] == a[key][rest][0]).all() and (b[key][rest] == b[key][rest][0]).all(), key
    assert (a["speed_B"][rest] == 0.0).all() and (b["speed_C"][rest] == 0.0).all()


def test_a_power_over_100_and_coasting_keep_their_own_laws(run_robotc, monkeypatch):
    """Without saturation a power over 100 is applied as it is: its speed law is its own, not
    that of another power with the other coast setting (1100 braking, 100 coasting)."""
    src = """
task main() {
  bFloatDuringInactiveMotorPWM = true;
  motor[motorB] = 100; motor[motorC] = 100; wait1Msec(300);
  bFloatDuringInactiveMotorPWM = false;
  motor[motorB] = 1100; motor[motorC] = 1000; wait1Msec(300);
  motor[motorB] = 0; wait1Msec(200);
  bFloatDuringInactiveMotorPWM = true; motor[motorC] = 0; wait1Msec(500);
}
"""
    def run():
        return run_robotc(src, time_limit_s=3, trace_period_s=0.01, fidelity=FULL.without("saturation"))
    a, b = run().trace.arrays(), stepwise(monkeypatch, run).trace.arrays()
    assert a["power_B"].max() == 1100 and len(a["t"]) == len(b["t"]) > 100
    assert_stepwise(a, b)


def test_a_row_where_the_motors_were_brought_shows_the_step_that_ended_there(run_robotc, monkeypatch):
    """A motor command brings the motors to its instant, and its row (and the next port's at
    the same instant) shows the step that ended there: begun before the transient settled, it
    still carries it, as a motor brought to each sample does. With a sample a second the
    stepwise run's steps are the run's own, so the speeds agree to round-off even where a
    transient settles (within 2e-12 rad/s otherwise: a run's own motor drops it at its own steps)."""
    src = """
task main() {
  motor[motorB] = 50; motor[motorC] = 30; wait1Msec(500);
  for (int i = 0; i < 60; i++) { motor[motorB] = 0; motor[motorC] = 20; wait1Msec(31); }
}
"""
    def run():
        return run_robotc(src, time_limit_s=5, trace_period_s=1.0)
    a, b = run().trace.arrays(), stepwise(monkeypatch, run).trace.arrays()
    assert len(a["t"]) == len(b["t"]) > 120
    assert_stepwise(a, b)
    # braked, B's transient is below 2e-12 rad/s at a command's rows, then gone
    tail = b["speed_B"][b["t"] > 1.0]
    assert ((tail > 0.0) & (tail < 2e-12)).any() and tail[-1] == 0.0


@pytest.mark.parametrize("block", [36, 37])
def test_a_block_that_fills_at_the_end_leaves_the_end_on_the_final_pose(run_robotc, monkeypatch, block):
    """Each sample a row (a watched variable), 37 in all: the end's row fills a block or is one
    past it, and is still the run's final pose, as when the blocks are larger."""
    src = "float v = 0; task main() { motor[motorB] = 50; motor[motorC] = 20; wait1Msec(330); }"
    def run():
        return run_robotc(src, time_limit_s=5, trace_period_s=0.01, watch=("v",))
    whole = run()
    monkeypatch.setattr("nxtemu.brick.trace_samples.BLOCK", block)
    split = run()
    assert len(whole.trace) == 37 and split.trace == whole.trace
    assert split.trace.rows[-1][1:4] == tuple(whole.final_pose)


def test_implied_samples_are_the_samples_taken_one_by_one(run_robotc):
    """The periodic samples implied by the period are the rows a sample taken at each period
    (as with a replay's timeline) gives, bit for bit, and the motor commands' rows between.
    (This program reads its encoders only at its commands' instants: a read between them,
    which the log does not record, may move a speed by 2e-12 rad/s in the step where a
    transient settles, DeferredSamples.)"""
    implied = run_robotc(PROGRAM, time_limit_s=8, trace_period_s=0.01).trace
    taken = run_robotc(PROGRAM, time_limit_s=8, trace_period_s=0.01, timeline=True).trace
    assert implied == taken
    t = implied.arrays()["t"]  # every period to the end at 5.864 s, the 243 motor commands, the end
    assert len(t) == 587 + 243 + 1 and np.isin(np.arange(587) / 100, t).all()


def test_where_blocks_split_the_samples_changes_nothing(run_robotc, monkeypatch):
    """A block goes on where the one before ended (the pose's sums, the last step), so a
    trace evaluated in blocks of 37 samples is the trace evaluated at once, bit for bit."""
    whole = run_robotc(PROGRAM, time_limit_s=8, trace_period_s=0.001).trace
    monkeypatch.setattr("nxtemu.brick.trace_samples.BLOCK", 37)
    split = run_robotc(PROGRAM, time_limit_s=8, trace_period_s=0.001).trace
    assert split == whole and len(whole) == 6108  # 165 blocks of 37



# The transients end while the wheels keep driving, a block or more before the last rows of
# their snapshot: then, after motor A's command, a snapshot whose wheels have no transient left,
# and after an encoder reset another.
DRIVE_ON = """
task main() {
  motor[motorB] = 50; motor[motorC] = 30; wait1Msec(2500);
  motor[motorA] = 40; wait1Msec(1000);
  nMotorEncoder[motorB] = 0; wait1Msec(500);
}
"""


@pytest.mark.parametrize("block", [1, 2, 37])
def test_blocks_after_the_one_where_a_transient_ended_go_on_on_its_arc(run_robotc, monkeypatch, block):
    """The rows after a transient has ended are on the arc from where it ended, also in the
    blocks after the one it ended in: those go on from that pose, not from their last row's
    (which would add that row's arc again)."""
    def run():
        return run_robotc(DRIVE_ON, time_limit_s=5, trace_period_s=0.01).trace
    whole = run()
    assert_stepwise(whole.arrays(), stepwise(monkeypatch, run).arrays())
    monkeypatch.setattr("nxtemu.brick.trace_samples.BLOCK", block)
    assert run() == whole

# Motor writes every millisecond, motor C's changing its power at each (a law change, an
# entry), motor B's not at first (a row only: rows fill a block), then at each too (entries fill
# it first), with saturated writes among them, and a trace period of 0.1 s: a block fills long
# before its implied samples do.
BUSY_WRITER = """
task main()
{
    for (int i = 0; i < 3000; i++) {
        motor[motorB] = i < 1500 ? 40 : 40 + i % 2;
        motor[motorC] = i % 500 == 0 ? 120 : 50 + i % 2;
        wait1Msec(1);
    }
}
"""


def test_a_block_is_cut_when_its_rows_or_entries_fill_it(run_robotc, monkeypatch):
    """Rows and entries are bounded a block too (a program writing motors in a tight loop
    between two periodic samples), and where those cuts fall changes nothing either."""
    result = run_robotc(BUSY_WRITER, time_limit_s=5, trace_period_s=0.1)
    whole, end_ms = result.trace, int(result.sim_time_ms)
    cuts = []
    monkeypatch.setattr("nxtemu.brick.trace_samples.BLOCK", 37)
    original = DeferredSamples.cut
    monkeypatch.setattr(DeferredSamples, "cut", lambda self, end: cuts.append(
        (end, len(self.times), len(self.entries))) or original(self, end))
    split = run_robotc(BUSY_WRITER, time_limit_s=5, trace_period_s=0.1).trace
    # the 6,000 commands, a sample every 0.1 s to the end, and the end's
    assert split == whole and len(whole) == 6000 + end_ms // 100 + 1 + 1 and end_ms > 3000
    ends, rows, entries = zip(*cuts)
    assert len(cuts) >= 6000 // 38 and list(ends) == sorted(ends)
    # rows filled some blocks (checked at the next instant: a command an instant here), entries
    # others (checked at each)
    assert max(rows) == 37 and max(entries) == 38


# Three motor writes in one straight run of operations, so at one instant (the motor ports
# bring the drivetrain there at the first), every millisecond, motor C's power changing at
# every tenth
ONE_INSTANT_WRITER = """
task main()
{
    for (int i = 0; i < 600; i++) {
        motor[motorA] = 20; motor[motorB] = 40; motor[motorC] = 60 + i / 10;
        wait1Msec(1);
    }
}
"""


@pytest.mark.parametrize("op_cost_ns, most", [(10_000, 39), (0, 37)])
def test_a_block_whose_rows_fill_it_takes_the_rest_of_their_instant(run_robotc, monkeypatch, op_cost_ns,
                                                                    most):
    """The rows' room is checked where the motor ports bring the drivetrain to a new instant
    (MotorPorts.bring_to), so a block that fills at an instant takes all of that instant's
    commands: 13 instants of 3 commands in a block of 37 rows. Without the inline clock (here
    operations that cost no time) it is checked at each command, where Brick.synced_now brings
    the drivetrain to now, and the rest of the instant's commands go to the next block. Either
    way the trace is the trace evaluated at once."""
    options = SchedulerOptions(op_cost_ns=op_cost_ns)
    whole = run_robotc(ONE_INSTANT_WRITER, time_limit_s=2, trace_period_s=0.1, options=options).trace
    cuts = []
    monkeypatch.setattr("nxtemu.brick.trace_samples.BLOCK", 37)
    original = DeferredSamples.cut
    monkeypatch.setattr(DeferredSamples, "cut",
                        lambda self, end: cuts.append(len(self.times)) or original(self, end))
    split = run_robotc(ONE_INSTANT_WRITER, time_limit_s=2, trace_period_s=0.1, options=options).trace
    assert split == whole and len(whole) == 1800 + 7 + 1  # the commands, a sample every 0.1 s, the end
    assert max(cuts) == most and len(cuts) >= 1800 // most


def test_a_row_of_the_trace_takes_under_100_bytes(run_robotc):
    """Columns in typed arrays as narrow as their values: the pose and the speeds as doubles,
    the powers and the flags in a byte, the encoders in 4 (motor A's, always 0, in one): 71
    bytes a row of data (issue 14: at most 100 bytes a row)."""
    trace = run_robotc(PROGRAM, time_limit_s=8, trace_period_s=0.01).trace
    assert [c.typecode for c in trace._data] == list("dddd" + "bdbb" + "bdib" * 2)
    assert sum(c.itemsize * len(c) for c in trace._data) / len(trace) == 71


def test_a_trace_no_longer_changes_the_run(run_robotc):
    plain = run_robotc(PROGRAM, time_limit_s=8)
    traced = run_robotc(PROGRAM, time_limit_s=8, trace_period_s=0.001)
    assert traced.final_pose == plain.final_pose  # exactly: the run's pieces are its own
    assert traced.motors == plain.motors and traced.globals == plain.globals
    assert traced.operations == plain.operations and len(traced.trace) > 6000


def test_without_a_closed_form_the_drivetrain_is_brought_to_every_sample():
    noisy = replace(PAPER_ROBOT, disturbances=replace(PAPER_ROBOT.disturbances, encoder_noise_counts=2))
    slipping = replace(PAPER_ROBOT, disturbances=replace(PAPER_ROBOT.disturbances, slip_std=0.1))
    dc = replace(PAPER_ROBOT, motor=replace(PAPER_ROBOT.motor, model="dc"))
    assert Drivetrain(PAPER_ROBOT).closed_form
    assert not any(Drivetrain(robot).closed_form for robot in (noisy, slipping, dc))


def test_pending_samples_stay_within_a_block(run_robotc):
    result = run_robotc("task main() { motor[motorB] = 50; wait1Msec(30000); }",
                        time_limit_s=40, trace_period_s=0.001)
    t = result.trace.arrays()["t"]  # every period, the motor command and the end
    assert len(t) == 30003 > BLOCK and np.isin(np.arange(30001) / 1000, t).all()
    assert (np.diff(t) >= 0).all() and result.trace.rows[-1][0] == 30.00003


def test_motor_states_follow_the_motor_stepwise():
    motor = Motor(PAPER_ROBOT)
    motor.command(70)
    w_ss, tau = motor._first_order_target()
    times = np.arange(1, 301) * 0.01
    angles, speeds = [], []
    for _ in times:
        motor.advance(0.01)
        angles.append(motor.angle)
        speeds.append(motor.speed)
    one = np.array([len(times)])  # every row in the one snapshot
    # a line a port (one) of a value a snapshot (one): its state, law and port
    laws = np.array([[0.0], [0.0], [w_ss], [-w_ss], [tau], [1.0], [0.0], [0.0]])[:, None]
    (speed,), (degrees,) = port_columns(*laws, one, times, np.append(0.0, times[:-1]), False)
    assert degrees == pytest.approx(np.degrees(angles), rel=1e-13, abs=1e-11)
    assert speed == pytest.approx(speeds, rel=1e-13)
    settled = np.array(speeds) == w_ss  # stepwise, the transient is dropped below SETTLED_RAD
    assert settled.any() and np.array_equal(speed == w_ss, settled)
    # reversed, reset at the 100th row, with an offset: the counts Motor.count gives there
    motor.direction, motor._zero, motor.encoder_offset = -1, angles[99], 0.4
    laws[5:] = np.array([[-1.0], [angles[99]], [0.4]])[:, None]
    _, (counts,) = port_columns(*laws, one, times, np.append(0.0, times[:-1]), True)
    assert counts.dtype == np.int64 and counts.tolist() == [motor.count(angle) for angle in angles]
    assert counts[99] == 0 and counts[-1] < -1000


def test_a_stopped_motor_holds_one_count():
    """Braked from full speed, a motor's transient is followed until it is gone; from then on
    it reads the same count and speed 0.0 at every row, as a motor brought to each does."""
    motor = Motor(PAPER_ROBOT)
    w0 = motor.target(100, False)[0]
    motor.speed = w0
    w_ss, tau = motor.target(0, False)
    times = np.arange(1, 401) * 0.01
    laws = np.array([[0.0], [w0], [w_ss], [w0 - w_ss], [tau], [1.0], [0.0], [0.0]])[:, None]
    (speed,), (count,) = port_columns(*laws, np.array([len(times)]), times,
                                      np.append(0.0, times[:-1]), True)
    stopped = speed == 0.0
    assert stopped[-1] and not stopped[0] and np.array_equal(stopped, np.cumsum(stopped) > 0)
    assert len(set(count[stopped].tolist())) == 1 and count[stopped][0] == count[-1] > 0


def test_ports_side_by_side_are_each_port_on_its_own():
    """port_columns takes the ports a line each; each line's speeds and counts are what that
    port alone gives, bit for bit: one at rest, one braking to a stop from full speed, one
    reversed with an offset driving toward a target from standstill, over two snapshots."""
    motor = Motor(PAPER_ROBOT)
    full = motor.target(100, False)[0]
    (brake, tau_b), (drive, tau) = motor.target(0, False), motor.target(60, False)
    lengths = np.array([150, 250])
    s = np.concatenate((np.arange(150) * 0.01, np.arange(250) * 0.01))
    since = np.concatenate(([0.0], s[:149], [0.0], s[150:-1]))
    # a line a port, a value a snapshot: angle0, speed0, w_ss, a, tau, direction, zero, offset
    ports = np.array([
        [[0.0, 0.0], [0.0, 0.0], [0.0, 0.0], [0.0, 0.0], [tau, tau], [1.0, 1.0], [0.0, 0.0], [0.0, 0.0]],
        [[0.0, 30.0], [full, 1.0], [brake, brake], [full - brake, 1.0 - brake], [tau_b, tau_b], [1.0, 1.0],
         [0.0, 0.0], [0.0, 0.0]],
        [[0.0, 5.0], [0.0, 3.0], [drive, drive], [-drive, 3.0 - drive], [tau, tau], [-1.0, -1.0], [0.5, 0.5],
         [0.4, 0.4]]]).transpose(1, 0, 2)
    for quantised in (True, False):
        speeds, counts = port_columns(*ports, lengths, s, since, quantised)
        for p in range(3):
            alone = port_columns(*ports[:, p:p + 1], lengths, s, since, quantised)
            assert np.array_equal(speeds[p], alone[0][0]) and np.array_equal(counts[p], alone[1][0])
        assert counts.dtype == (np.int64 if quantised else np.float64)
        assert (speeds[0] == 0.0).all() and speeds[1][-1] == 0.0 and speeds[2][-1] != 0.0


def test_poses_follow_the_plant_stepwise():
    plant, left, right = DiffDrive(PAPER_ROBOT, Pose(0.2, -0.1, 0.5)), Motor(PAPER_ROBOT), Motor(PAPER_ROBOT)
    left.command(30)
    right.command(90)
    (wl, tl), (wr, tr) = left._first_order_target(), right._first_order_target()
    times = np.arange(1, 201) * 0.013
    expected = []
    for _ in times:
        profiles = left.profile(0.013), right.profile(0.013)
        expected.append(plant.advance(0.013, *profiles))
        left.advance(0.013)
        right.advance(0.013)
    c, b = PAPER_ROBOT.wheel_radius, PAPER_ROBOT.axle_length
    one = np.array([len(times)])
    x, y, theta, _ = poses(np.array([[0.2], [-0.1], [0.5]]), np.array([[wl], [-wl], [tl]]),
                        np.array([[wr], [-wr], [tr]]), one, times, np.append(0.0, times[:-1]), c, b)
    assert np.column_stack((x, y, theta)) == pytest.approx(np.array(expected), abs=1e-13)
    assert math.isclose(theta[-1], 0.5 + c / b * (right.angle - left.angle), abs_tol=1e-13)



@pytest.mark.parametrize("power", [0, 60], ids=["held", "arc"])
def test_poses_split_at_any_row_go_on_from_the_carry(power):
    """A snapshot's rows split in two at any row, before, at or after the one where the
    transient ends, the second part going on from the first's `onward`: the poses of the rows
    evaluated at once, bit for bit (braked to a stop: held there; else on the arc from there)."""
    left, right = Motor(PAPER_ROBOT), Motor(PAPER_ROBOT)
    left.speed, right.speed = left.target(100, False)[0], 3.0
    right.command(power)
    laws = [np.array([[w], [m.speed - w], [tau]]) for m in (left, right)
            for w, tau in [m._first_order_target()]]
    s = np.arange(1, 61) * 0.05
    since = np.append(0.0, s[:-1])
    c, b, pose0 = PAPER_ROBOT.wheel_radius, PAPER_ROBOT.axle_length, np.array([[0.2], [-0.1], [0.5]])
    *whole, _ = poses(pose0, *laws, np.array([60]), s, since, c, b)
    for k in range(1, 60):
        *head, onward = poses(pose0, *laws, np.array([k]), s[:k], since[:k], c, b)
        *tail, _ = poses(pose0, *laws, np.array([60 - k]), s[k:], since[k:], c, b, onward)
        assert all(np.array_equal(np.append(h, t), w) for h, t, w in zip(head, tail, whole)), k
    moved = np.diff(whole[0][-10:]) != 0.0
    assert moved.all() if power else not moved.any()

def test_the_pose_sums_add_each_run_of_rows_in_turn():
    """x and y add up a row's step after another, from each run's start, bit for bit as a loop
    does (so where a block splits a run changes nothing), for runs of every class of length."""
    rng = np.random.default_rng(1)
    lengths = np.concatenate([rng.integers(1, 9, 50), rng.integers(9, 65, 20), rng.integers(65, 513, 5),
                              [600, 1500]])
    rng.shuffle(lengths)
    heads = np.cumsum(lengths) - lengths
    first = np.zeros(lengths.sum(), dtype=bool)
    first[heads] = True
    steps, start = rng.standard_normal((2, len(first))) * 1e-3, rng.standard_normal((2, len(first)))
    expected: list[list[float]] = [[], []]
    for line in range(2):  # x and y, summed alike
        for head, length in zip(heads, lengths):
            total = start[line, head]
            for step in steps[line, head:head + length]:
                total = total + step
                expected[line].append(total)
    sums = _chain(start[0] + 1j * start[1], steps[0] + 1j * steps[1], first)
    assert np.array_equal(sums.real, expected[0]) and np.array_equal(sums.imag, expected[1])



def test_a_rows_quadrature_is_the_same_whatever_rows_are_beside_it():
    """_quadrature works out the rows of a number of panels together; each row's increments
    are the same alone as among others (so where a block splits the rows changes nothing), for
    one panel to many, equal and different time constants."""
    rng = np.random.default_rng(3)
    rows = 300
    tl = rng.choice([0.02, 0.05, 0.5], rows)
    tr = np.where(rng.random(rows) < 0.5, tl, 2 * tl)
    t0 = rng.uniform(0.0, 0.3, rows)
    t1 = t0 + rng.choice([0.004, 0.01, 0.02, 0.03, 0.05, 0.2], rows)
    theta0 = rng.uniform(-3.0, 3.0, rows)
    (wl, al), (wr, ar) = rng.uniform(-20.0, 20.0, (2, 2, rows))
    wheels = (wl, al, tl, wr, ar, tr)
    c, b = PAPER_ROBOT.wheel_radius, PAPER_ROBOT.axle_length
    qx, qy = _quadrature(t0, t1, theta0, wheels, c, b)
    for i in range(rows):
        one = slice(i, i + 1)
        alone = _quadrature(t0[one], t1[one], theta0[one], tuple(w[one] for w in wheels), c, b)
        assert (alone[0][0], alone[1][0]) == (qx[i], qy[i]), i

def test_columns_given_as_arrays_are_stored_as_rows_appended_one_by_one():
    columns = column_names([])[:4]
    one_by_one, at_once = Trace(columns), Trace(columns)
    values = [np.array([0.5, 1.5]), np.array([3, 200], dtype=np.int64),
              np.array([1, 2], dtype=np.int8), [7, 2.5]]
    for row in zip(*(list(v) for v in values)):
        one_by_one.append([v.item() if isinstance(v, np.generic) else v for v in row])
    at_once.extend(values)
    assert at_once.rows == one_by_one.rows == [(0.5, 3, 1, 7), (1.5, 200, 2, 2.5)]
    assert [c.typecode for c in at_once._data] == [c.typecode for c in one_by_one._data] == list("dibd")
    at_once.extend([np.array([2.5]), np.array([-2 ** 40]), np.array([1.0]), [1]])
    assert [c.typecode for c in at_once._data] == list("dqdd") and at_once.rows[-1] == (2.5, -2 ** 40, 1.0, 1)


@pytest.mark.parametrize("values, code, stored", [
    (np.array([-128, 127], dtype=np.int8), "b", [-128, 127]),  # every int8 fits: not looked at
    (np.array([True, False]), "b", [1, 0]),
    (np.array([200, 3], dtype=np.uint8), "i", [200, 3]),  # a uint8 may not fit a byte: looked at
    (np.array([3, 7], dtype=np.uint8), "b", [3, 7]),
    (np.array([-129, 5], dtype=np.int16), "i", [-129, 5]),
    (np.array([2 ** 31, 0], dtype=np.uint32), "q", [2 ** 31, 0])])
def test_an_array_of_integers_widens_a_column_only_as_its_values_need(values, code, stored):
    """A column holding every value of the array's dtype takes it as it is; otherwise the
    values' range says how wide the column becomes, as appending them one by one does."""
    trace, one_by_one = Trace(["n"]), Trace(["n"])
    trace.extend([values])
    for value in values.tolist():
        one_by_one.append([value])
    assert trace._data[0].typecode == one_by_one._data[0].typecode == code
    assert trace.rows == one_by_one.rows == [(value,) for value in stored]
    wide = Trace(["n"], [(2 ** 40,)])  # a column of 8-byte integers takes a byte's as they are
    wide.extend([values])
    assert wide._data[0].typecode == "q" and wide.rows[1:] == [(value,) for value in stored]


# Speed regulation: the firmware changes the powers at its own ticks (every nPidUpdateInterval
# ms), between the periodic samples and at them, while the program waits.
PID_PROGRAM = """
task main() {
  nPidUpdateInterval = %d;
  nMotorPIDSpeedCtrl[motorB] = mtrSpeedReg; nMotorPIDSpeedCtrl[motorC] = mtrSpeedReg;
  motor[motorB] = 50; motor[motorC] = 30; wait1Msec(1500);
  motor[motorB] = 80; motor[motorA] = 40; wait1Msec(1000);
  nMotorEncoder[motorB] = 0; motor[motorC] = -60; wait1Msec(25);
  motor[motorB] = 0; motor[motorC] = 0; wait1Msec(1000);
}
"""


@pytest.mark.parametrize("interval, period", [(7, 0.005), (7, 0.037), (10, 0.025)])
def test_a_sample_after_the_firmware_acted_between_samples_sees_what_it_did(
        run_robotc, monkeypatch, interval, period):
    """A firmware tick between two samples is seen by the next sample, not by the one before
    it (its entry's key is 2 t: the first implied sample at or after t)."""
    def run():
        return run_robotc(PID_PROGRAM % interval, time_limit_s=4, trace_period_s=period)
    a, b = run().trace.arrays(), stepwise(monkeypatch, run).trace.arrays()
    assert len(a["t"]) == len(b["t"]) > 100
    assert_stepwise(a, b)


# At 50 ms, on a sample and on a tick: a command, then speed regulation switched on, which puts
# the firmware's first tick there, at the instant the drivetrain has reached already (after the
# sample there and after the command); the tick sets the regulated PWM, 0 (no error yet).
LATE_TICK = """
task main() {
  motor[motorA] = 30; wait1Msec(50);
  motor[motorA] = 50; nMotorPIDSpeedCtrl[motorA] = mtrSpeedReg; wait1Msec(25);
  motor[motorA] = 20; wait1Msec(50);
}
"""


@pytest.mark.parametrize("block", [1, 2, 8192])
def test_a_tick_at_an_instant_already_reached_comes_after_the_sample_there(
        run_robotc, monkeypatch, free_cpu, block):
    """The sample at 50 ms was taken before the command there (power 30); the firmware's tick
    at 50 ms, which came after the command, is after it too (not seen until 60 ms)."""
    monkeypatch.setattr("nxtemu.brick.trace_samples.BLOCK", block)

    def run():
        return run_robotc(LATE_TICK, time_limit_s=1, trace_period_s=0.01, options=free_cpu)
    a, b = run().trace.arrays(), stepwise(monkeypatch, run).trace.arrays()
    at = np.flatnonzero(b["t"] == 0.05)
    assert list(b["power_A"][at]) == [30, 50] and b["power_A"][at[-1] + 1] == 0
    assert len(a["t"]) == len(b["t"])
    assert_stepwise(a, b)


@pytest.mark.parametrize("interval, period", [(7, 0.01), (10, 0.005), (1, 0.005)])
@pytest.mark.parametrize("block", [1, 2, 3, 37])
def test_blocks_cut_while_the_firmware_acts_change_nothing(run_robotc, monkeypatch, interval, period, block):
    """Blocks cut by the firmware's entries, at its own instants (at a sample's too), give the
    trace evaluated at once bit for bit: a sample at a tick's instant sees every change there,
    and a block cut with nothing to evaluate does not go on from a step of another snapshot."""
    def run():
        return run_robotc(PID_PROGRAM % interval, time_limit_s=4, trace_period_s=period).trace
    whole = run()
    monkeypatch.setattr("nxtemu.brick.trace_samples.BLOCK", block)
    assert run() == whole


TETRIX_DRIVE = """
#pragma config(Hubs,  S1, HTMotor,  HTMotor,  none,     none)
#pragma config(Sensor, S1,     ,               sensorI2CMuxController)
#pragma config(Motor,  mtr_S1_C1_1,     left,     tmotorTetrix, openLoop)
#pragma config(Motor,  mtr_S1_C2_1,     right,    tmotorTetrix, openLoop, reversed)
task main() {
  for (int i = 0; i < 40; i++) {
    motor[left] = 30 + i; motor[right] = 70 - i; motor[motorB] = i; wait1Msec(30);
  }
  motor[left] = 0; motor[right] = 0; wait1Msec(500);
}
"""


def test_wheels_on_tetrix_shafts_follow_the_shafts_laws_and_the_ports_powers_stay_whole(
        run_robotc, monkeypatch):
    """TETRIX shafts as the wheels (first-order, so the trace takes snapshots): the wheels'
    laws come from the shafts' powers, which the drivetrain holds as floats, while the NXT
    ports' powers stay whole numbers, as stepwise."""
    from nxtemu.robot.config import robot_from_table
    robot = robot_from_table({"wheel_radius": 0.0508, "axle_length": 0.38, "right_reversed": True,
                              "tetrix": {"left": ["mtr_S1_C1_1"], "right": ["mtr_S1_C2_1"],
                                         "motor": {"model": "first_order"}}})
    laws = []
    original = Drivetrain.laws
    monkeypatch.setattr(Drivetrain, "laws", lambda self, *args: laws.append(1) or original(self, *args))

    def run():
        return run_robotc(TETRIX_DRIVE, robot=robot, time_limit_s=2, trace_period_s=0.01)
    fast = run().trace
    assert laws  # from snapshots
    slow = stepwise(monkeypatch, run).trace
    assert [c.typecode for c in fast._data] == [c.typecode for c in slow._data]
    a, b = fast.arrays(), slow.arrays()
    assert len(a["t"]) == len(b["t"]) > 200 and a["power_B"].max() == 39
    assert_stepwise(a, b)
    assert a["x"][-1] > 0.5 and abs(a["theta"][-1]) > 0.02  # driven by the shafts, turning
