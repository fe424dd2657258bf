"""Trace samples taken from snapshots of the drivetrain and evaluated in blocks.

Bringing the motors and the plant to every sample instant made a trace cost several times the
run itself (a piece of integration and a row of Python per sample) and moved where the run's
own pieces begin. With first-order motors (Drivetrain.closed_form) a sample instead keeps the
drivetrain's snapshot (its state where it was last brought, with the laws it follows from
there: one object until a law changes, so most samples share one), and a block of samples
becomes the trace's columns at once (nxtemu.robot.plant_samples, numpy). The periodic samples
cost nothing while the program runs: their times follow from the period, and the log holds
only a motor command's row and what changes (DeferredSamples). The values agree with stepwise
evaluation to round-off (a value at a rounding boundary of the CSV's `%.9g` may print one unit
apart in its 9th digit), and a traced run's own results are exactly the untraced run's.
"""

from __future__ import annotations

from typing import Callable, Protocol

import numpy as np

from nxtemu.robot.plant_batch import as_column, as_table
from nxtemu.robot.plant_samples import port_columns, poses

# Implied samples held before they are evaluated, and the most rows and entries a block holds
# (a log reads it when it is made: a test may set a smaller one)
BLOCK = 8192
PORTS = 3
# A snapshot's point: motor time, plant time, x, y, theta, the wheels' speeds where the plant's
# piece began; then per port its angle, speed, direction, encoder zero and offset.
_POINT = 7
PORT_FIELDS = 5
SPEEDS = _POINT + 1  # the first port's speed
DIRECTIONS = _POINT + 2  # the first port's direction
_FIELDS = _POINT + PORTS * PORT_FIELDS  # a point's values


class Snapshot:
    """The drivetrain's state where its motors and its plant were last brought
    (Drivetrain.snapshot): its `point` (the values above) and its `inputs`, what the speed laws
    and the powers the trace shows follow from (Drivetrain.laws). It has no __init__, so that
    making one calls no Python function (the drivetrain makes one at most law changes):
    Drivetrain.snapshot sets the two, as `new_snapshot` does."""

    __slots__ = ("point", "inputs")
    point: list[float] | tuple[float, ...]
    inputs: tuple


def new_snapshot(point: list[float] | tuple[float, ...], inputs: tuple) -> Snapshot:
    """A Snapshot of `point` and `inputs`."""
    snap = Snapshot()
    snap.point, snap.inputs = point, inputs
    return snap


class Snapshots(Protocol):
    """What the samples are taken from (the Drivetrain), which calls its `trace_log`'s `changed`
    after each change of a law."""

    time: float
    motor_time: float
    motor_from: float
    acting: bool
    trace_log: DeferredSamples | None

    def step_start(self) -> float: ...

    def snapshot(self) -> Snapshot: ...

    def laws(self, snaps: list[Snapshot], points: np.ndarray) -> tuple[np.ndarray, np.ndarray]: ...

    def pose_here(self, t: float) -> tuple[float, float, float] | None: ...

    def bring_to_present(self) -> None: ...

    def settle_plant(self) -> None: ...


_NO_SNAPSHOT = new_snapshot((), ())  # none of the drivetrain's: what the log has before its first
_ENTRY = 5  # an entry: rows before it, its key, the snapshot's index, motor time, flags


# The evaluation's numpy temporaries come and go a block at a time: glibc's malloc gives the
# top of its heap back to the system once 128 KB of it is free, and takes it again at the next
# block, a page fault a page (about 1,000 a traced 60 s control loop, a tenth of its time). A
# block of memory mapped and freed once raises its thresholds past a block's arrays (it adapts
# them to the largest mapped block freed, docs/performance.md); elsewhere it is an allocation.
_HEAP_HINT = 1 << 18  # doubles: 2 MB


def _keep_heap() -> None:
    np.empty(_HEAP_HINT)


def _bits(flags: list[bool]) -> int:
    """Flags as the bits of an integer, bit p for flag p."""
    return sum(flag << p for p, flag in enumerate(flags))


class DeferredSamples:
    """Samples waiting to be evaluated, in a log of the least that tells them apart.

    A sample of its own (a motor command's, the end's, or each one when something is read at
    every sample) is a row: its time and the motor time (where a motor brought forward would
    have dropped a settled transient), two lists, with the watched values. The periodic
    samples are implied by the period: nothing is logged for them. What rows and implied
    samples share, the snapshot and the saturation flags (an integer, bit p for port p), is an
    entry, written where they change: the drivetrain calls `changed` after a law changes (a
    power, a direction, coasting, an encoder reset, at a command or at the firmware's own
    instants) and the motor ports `flagged` after a flag does, so a row is two appends of
    values that exist already (MotorPorts.set_power makes them) and the run does nothing at
    the periodic samples' instants. An implied sample
    takes its snapshot, flags and motor time from the latest row or entry before it. (What is
    not logged: where the motors were brought forward by an encoder read or a firmware tick
    that changed nothing. A sample taken there, as with a watched variable, sees it; an implied
    one starts its step at the record before, so in the one step where a transient falls
    below SETTLED_RAD it may show the transient's last 2e-12 rad/s where the other shows w_ss,
    or the reverse: docs/performance.md.)

    A block ends when its implied samples reach BLOCK (Brick.sync cuts it there), when its
    rows or entries do (the rows the motor ports append are counted where they bring the
    drivetrain to a new instant, so a block may take the rest of the instant's commands beyond
    BLOCK: MotorPorts.bring_to), and at the end of the run. It goes on where the one before
    ended (the pose, the last sample's time in its snapshot), so where the blocks split the run
    changes nothing in the values."""

    def __init__(self, drive: Snapshots, period_ns: int, wheel_radius: float, axle_length: float,
                 quantised: bool, watch: list[Callable[[], float]], saturated: list[bool],
                 emit: Callable[[list], None]):
        self.drive = drive
        self.period_ns = period_ns
        self.geometry = (wheel_radius, axle_length)
        self.quantised = quantised
        self.watch = watch  # the watched values' readers
        self.saturated = saturated  # each port's flag, as the motor ports keep it
        self.flags = _bits(saturated)  # the same as an entry holds them
        self.emit = emit  # takes the evaluated columns, in the trace's order
        # periodic samples implied by the period; False when something is read at each (the
        # watched variables here, the replay's timeline: the brick sets it), so that each is a row
        self.implicit = not watch
        # the rows' times [s] (the drivetrain's, t_ns / 1e9, which gives t_ns back exactly:
        # _rows) and the drivetrain's motor time at each: lists, whose append is a quarter of a
        # typed array's (which parses its argument), of values that exist already, floats,
        # which pack into numpy at a third of large integers' cost; the same two lists from
        # block to block, cleared in place, since the motor ports append to them
        # (MotorPorts.log_rows)
        self.times: list[float] = []
        self.motor_times: list[float] = []
        self.watched: list[float] = []  # len(watch) a row
        self.entries: list[tuple] = []
        self.snaps: list[Snapshot] = []  # the block's snapshots; an entry holds its index
        self.snap = _NO_SNAPSHOT  # the latest entry's snapshot
        self.start_ns = self.taken_ns = 0  # the block's implied samples: start_ns, ... before taken_ns
        self.block = BLOCK
        self.due_ns = self.block * period_ns  # when the implied samples fill a block
        # where the last block ended: its last row's s (plant, motors), the x and y the next block's
        # sums go on from (poses' onward), and where the motors' step to it began
        self.carry: tuple[float, float, float, float, float] | None = None
        _keep_heap()
        drive.trace_log = self
        self._write(-2, drive.snapshot(), drive.motor_time, self.flags)  # where the run starts

    def changed(self) -> None:
        """After a law (or, through `flagged`, a saturation flag) changed, at the drivetrain's
        time: an entry, for the samples after that instant, and for the one at it if the
        firmware acted there (a sample at a program command's instant was taken before the
        command; one at the firmware's instant sees what the firmware did, as the drivetrain
        brought to it)."""
        drive, entries = self.drive, self.entries
        snap = drive.snapshot()
        if snap is not self.snap:  # _write, written out (this runs at every power change)
            self.snap = snap
            self.snaps.append(snap)
        t_ns = round(drive.time * 1e9)
        # the motor time where the step began: Drivetrain.step_start, written out
        entries.append((len(self.times), 2 * t_ns + (not drive.acting), len(self.snaps) - 1,
                        drive.motor_from if drive.motor_time == drive.time else drive.motor_time,
                        self.flags))
        if len(entries) > self.block:
            # the firmware's may act again at t_ns: a sample at t_ns, which sees all it does
            # there, is left to the next block (the entries at t_ns move there with it)
            self.cut_after(t_ns - 1 if drive.acting else t_ns)

    def flagged(self) -> None:
        """After a port's saturation flag changed (the motor ports keep them): an entry."""
        self.flags = _bits(self.saturated)
        self.changed()

    def _write(self, key: int, snap: Snapshot, motor_time: float, flags: int) -> None:
        """An entry: the rows before it, its key in time order (2 t + 1 for a change at t ns after
        the samples at t, 2 t before them, -2 before all), its snapshot's index, the motor time
        and the flags."""
        if snap is not self.snap:
            self.snap = snap
            self.snaps.append(snap)
        self.entries.append((len(self.times), key, len(self.snaps) - 1, motor_time, flags))

    def row(self, t_ns: int, motor_time: float) -> None:
        """A sample's row at t_ns, the drivetrain's time, with where the motors' step to it began."""
        self.times.append(t_ns / 1e9)
        self.motor_times.append(motor_time)

    def command(self, t_ns: int, motor_time: float) -> None:
        """A motor command's row on the long path (MotorPorts.set_power's short path writes it
        out); the block cut after it once its rows fill it."""
        self.row(t_ns, motor_time)
        if len(self.times) > self.block:
            self.cut_after(t_ns)

    def sample(self, t_ns: int) -> None:
        """A sample at t_ns, a row of its own, with the watched values read now: every sample
        when they are not implied, else the end's, after the implied samples up to t_ns."""
        if len(self.times) >= self.block:  # before the row: the end's is left to `finish`
            self.cut_after(t_ns)
        if self.implicit:
            self.taken_ns = max(self.taken_ns, self._after(t_ns))
        self.row(t_ns, self.drive.step_start())
        if self.watch:
            self.watched.extend([float(get()) for get in self.watch])

    def _after(self, t_ns: int) -> int:
        """The first implied sample's time after t_ns (the rows and entries up to t_ns come
        before it), at least the block's start."""
        start, period = self.start_ns, self.period_ns
        return max(start, start + ((t_ns - start) // period + 1) * period)

    def cut_after(self, t_ns: int) -> None:
        """The block evaluated up to t_ns, its rows and entries, and the implied samples to then."""
        self.cut(self._after(t_ns))

    def cut_due(self, t_ns: int) -> None:
        """The blocks whose implied samples are all before t_ns (the drivetrain's time) evaluated
        (Brick.sync, once the drivetrain has been brought to t_ns)."""
        while self.due_ns <= t_ns:
            self.cut(self.due_ns)

    def finish(self) -> None:
        """At the end of the run: the drivetrain brought to its time, as the run's results read
        it, and every sample evaluated, the last one (the end's) on the run's final pose."""
        self.drive.bring_to_present()
        columns = self._flush(max(self.taken_ns, self.start_ns))
        if columns is not None:
            here = self.drive.pose_here(columns[0][-1])
            if here is not None:  # the plant was brought to the last sample (the same to round-off)
                for column, value in zip(columns[1:4], here):
                    column[-1] = value
            self.emit(columns)

    def cut(self, end_ns: int) -> None:
        """Evaluate the pending samples before end_ns, a time of the grid, into the trace."""
        columns = self._flush(end_ns)
        if columns is not None:
            self.emit(columns)

    def _flush(self, end_ns: int) -> list | None:
        """The columns of the pending samples before end_ns, implied samples and rows (None:
        there are none), and a new block from end_ns. Entries from end_ns on (the firmware's,
        up to the drivetrain's time, when samples are implied) go to the new block, after the
        latest before it."""
        self.taken_ns = end_ns
        entries, later = self.entries, []
        while self.implicit and len(entries) > 1 and entries[-1][1] >= 2 * end_ns:
            later.append(entries.pop())
        kept = entries[-1]  # the block's latest entry: where the next goes on from
        pending = len(self.times) + (end_ns - self.start_ns) // self.period_ns * self.implicit
        columns = self._columns(kept[2]) if pending else None
        if columns is None and kept[2] != 0:  # the carry is the block's first snapshot's: not the next's
            self.carry = None
        snaps = self.snaps
        self.times.clear()  # in place: see __init__
        self.motor_times.clear()
        self.watched, self.entries, self.snaps = [], [], []
        self.start_ns = end_ns
        self.due_ns = self.start_ns + self.block * self.period_ns
        self.snap = _NO_SNAPSHOT
        for key, entry in ((-2, kept), *((entry[1], entry) for entry in reversed(later))):
            self._write(key, snaps[entry[2]], entry[3], entry[4])
        return columns

    def _rows(self) -> tuple[np.ndarray, ...]:
        """Each pending sample in order: its time [ns], its snapshot's index, the motor time and
        the flags (bit p for port p). A row takes its snapshot and flags from the latest entry
        before it, an implied sample all three from the latest record, row or entry, before it.

        The implied samples are a grid, so where each record falls among them is arithmetic:
        its grid index, the first implied sample after it (a row or an entry at t comes after
        the implied sample at t: that one was taken first)."""
        entries = as_table(self.entries, _ENTRY)
        # a row's time in ns: t_ns / 1e9 times 1e9 is t_ns to within 2^-52 t_ns, under half a
        # ns below 2^51 ns (26 days; a run is at most one, docs/limits.md), so rounded it is
        # t_ns again
        times_ns = np.rint(as_column(self.times, len(self.times)) * 1e9)
        row_mt = as_column(self.motor_times, len(self.times))
        before = entries[:, 0].astype(np.int64)  # entry e comes before row before[e]
        entry_flags = entries[:, 4]
        # each row's entry: the last of those before it (their count up to it, less one)
        latest = np.cumsum(np.bincount(before, minlength=len(times_ns) + 1))[:len(times_ns)] - 1
        row_snap, row_flags = entries[:, 2].take(latest), entry_flags.take(latest)
        n = (self.taken_ns - self.start_ns) // self.period_ns if self.implicit else 0
        if not n:
            return times_ns, row_snap, row_mt, row_flags
        times = times_ns.astype(np.int64)
        start, period = self.start_ns, self.period_ns
        row_grid = np.clip((times - start) // period + 1, 0, n)
        keys = entries[:, 1].astype(np.int64)  # 2 t (+ 1 after the sample at t), -2 before all
        # the first implied sample at key 2 t_s >= the entry's: at or after t for the firmware's
        # (2 t), after t for a command's (2 t + 1), also where t falls between samples
        entry_grid = np.clip(-((2 * start - keys) // (2 * period)), 0, n)
        # each implied sample's latest entry and latest row before it (-1: none), and of the two
        # the later written (entries and rows are written in the order of their grid): the
        # row, if there is one since that entry, else the entry (whose snapshot and flags the
        # row has)
        entry = np.cumsum(np.bincount(entry_grid, minlength=n + 1))[:n] - 1
        rows_before = np.cumsum(np.bincount(row_grid, minlength=n + 1))[:n]
        motor_time = entries[:, 3].take(entry)
        if len(times):
            row = rows_before - 1
            np.copyto(motor_time, row_mt.take(row), where=row >= before.take(entry))
        # in order: the rows after the implied samples before them, the implied ones in between
        at_row, at_implied = np.arange(len(times)) + row_grid, np.arange(n) + rows_before
        implied = start + period * np.arange(n, dtype=np.int64)
        columns = []
        for rows, samples in ((times, implied), (row_snap, entries[:, 2].take(entry)), (row_mt, motor_time),
                              (row_flags, entry_flags.take(entry))):
            column = np.empty(len(times) + n, dtype=rows.dtype)
            column[at_row], column[at_implied] = rows, samples
            columns.append(column)
        return tuple(columns)

    def _columns(self, last: int) -> list:
        """The pending samples as the trace's columns, numpy arrays (the powers and the watched
        variables with the types they were given: whole numbers stay integers); `last` is the
        snapshot the next block goes on in."""
        t_ns, which, motor_time, flags = self._rows()
        flags = flags.astype(np.int8)
        t = t_ns / 1e9
        # a snapshot's rows follow each other (the drivetrain never returns to one)
        which = which.astype(np.int64)  # each row's snapshot
        snaps = self.snaps
        self.drive.settle_plant()  # the snapshots' poses, worked out with the plant's pending pieces
        points = as_table([snap.point for snap in snaps], _FIELDS).T  # a field a line
        laws, powers = self.drive.laws(snaps, points.T)
        laws = laws.T  # (w_ss, a, tau) a line each, ports then wheels
        lengths = np.bincount(which, minlength=len(snaps))  # each snapshot's rows, one after another
        motor_t0 = points[0].repeat(lengths)
        s, s_plant = t - motor_t0, t - points[1].repeat(lengths)
        # each row's step starts at the row before in its snapshot (the last block's last for the
        # first, if it goes on in it), or where a motor was brought forward since
        first = np.empty(len(t), dtype=bool)
        np.not_equal(which[1:], which[:-1], out=first[1:])
        before, before_plant = np.empty(len(t)), np.empty(len(t))
        before[1:], before_plant[1:] = s[:-1], s_plant[:-1]
        carry = self.carry if which[0] == 0 else None
        first[0] = carry is None
        if carry is not None:
            before_plant[0], before[0] = carry[:2]
        np.copyto(before, 0.0, where=first)
        np.copyto(before_plant, 0.0, where=first)
        # a row at the instant of the one before is no step of its own: the motors' step to it
        # began where that row's did
        if carry is not None and before[0] == s[0]:
            before[0] = carry[4]
        before = before.take(np.maximum.accumulate(np.where(first | (before != s), np.arange(len(s)), 0)))
        since = np.maximum(before, motor_time - motor_t0)
        c, b = self.geometry
        wheels = 3 * PORTS
        *pose, onward = poses(points[2:5], laws[wheels:wheels + 3], laws[wheels + 3:], lengths, s_plant,
                              before_plant, c, b, None if carry is None else carry[2:4])
        self.carry = (s_plant[-1], s[-1], *onward, before[-1]) if which[-1] == last else None
        powers = powers.T.repeat(lengths, axis=1)
        columns: list = [t, *pose]
        # the ports side by side: a line a port of each of angle, speed, direction, zero, offset
        state = points[_POINT:_POINT + PORTS * PORT_FIELDS].reshape(PORTS, PORT_FIELDS, -1).transpose(1, 0, 2)
        law = laws[:3 * PORTS].reshape(PORTS, 3, -1).transpose(1, 0, 2)  # w_ss, a, tau, a line a port
        speeds, encoders = port_columns(*state[:2], *law, *state[2:], lengths, s, since, self.quantised)
        for p in range(PORTS):
            columns += [powers[p], speeds[p], encoders[p], (flags >> p) & 1]
        if self.watch:
            watched = np.array(self.watched, dtype=float).reshape(-1, len(self.watch))
            columns += list(watched.T)
        return columns
