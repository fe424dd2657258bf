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

import math
from typing import Callable, Protocol

import numpy as np

from nxtemu.robot.plant_batch import as_table
from nxtemu.robot.plant_samples import port_columns, poses

BLOCK = 8192  # samples held before they are evaluated
PORTS = 3
# A snapshot's point: motor time, plant time, x, y, theta, the wheels' speeds where the plant's
# piece began; then per port its angle, speed, direction, encoder zero and offset.
_POINT = 7
PORT_FIELDS = 5
SPEEDS = _POINT + 1  # the first port's speed
_FIELDS = _POINT + PORTS * PORT_FIELDS  # a point's values



class Snapshot:
    """The drivetrain's state where its motors and its plant were last brought (Drivetrain.snapshot)."""

    __slots__ = ("point", "powers", "inputs")

    def __init__(self, point: tuple[float, ...], powers: tuple[float, ...], inputs: tuple = ()):
        self.point = point
        self.powers = powers  # each port's applied power, as the trace shows it
        self.inputs = inputs  # what the speed laws follow from (Drivetrain.laws)


class Snapshots(Protocol):
    """What the samples are taken from (the Drivetrain). `_snapshot` is its snapshot while
    nothing has changed (None once a law has), read at every sample to tell whether it is new."""

    motor_time: float
    _snapshot: Snapshot | None

    def snapshot(self) -> Snapshot: ...

    def laws(self, snaps: list[Snapshot], points: np.ndarray) -> np.ndarray: ...

    def pose_here(self, t: float) -> tuple[float, float, float] | None: ...

    def bring_to_present(self) -> None: ...

    def settle_plant(self) -> None: ...


_NO_SNAPSHOT = Snapshot((), ())  # none of the drivetrain's: what the log has before its first
_ENTRY = 4 + PORTS  # an entry: rows before it, its key, the snapshot's index, motor time, flags


# The evaluation's numpy temporaries come and go a block at a time: glibc's malloc gives the
# top of its heap back to the system once 128 KB of it is free, and takes it again at the next
# block, a page fault a page (about 1,000 a traced 60 s control loop, a tenth of its time). A
# block of memory mapped and freed once raises its thresholds past a block's arrays (it adapts
# them to the largest mapped block freed, docs/performance.md); elsewhere it is an allocation.
_HEAP_HINT = 1 << 18  # doubles: 2 MB


def _keep_heap() -> None:
    np.empty(_HEAP_HINT)


class DeferredSamples:
    """Samples waiting to be evaluated, in a log of the least that tells them apart.

    A sample of its own (a motor command's, the end's, or each one when something is read at
    every sample) is a row: its time and the motor time (where a motor brought forward would
    have dropped a settled transient), two lists, with the watched values. The periodic
    samples are implied by the period. What rows and implied samples share, the snapshot and
    the saturation flags (and the motor time of implied samples), is an entry written only
    where it changes: before a row, or as a mark before the implied samples from its time on.
    A row costs two appends of values that exist already (MotorPorts.set_power makes them).

    A block goes on where the one before ended (the pose, the last sample's time in its
    snapshot), so where the blocks split the run changes nothing in the values."""

    def __init__(self, drive: Snapshots, period_ns: int, wheel_radius: float, axle_length: float,
                 quantised: bool, watch: list[Callable[[], float]], saturated: list[bool],
                 emit: Callable[[list], None]):
        self.drive = drive
        self.period_ns = period_ns
        self.geometry = (wheel_radius, axle_length)
        self.quantised = quantised
        self.watch = watch  # the watched values' readers
        self.saturated = saturated  # each port's flag, as the motor ports keep it
        self.emit = emit  # takes the evaluated columns, in the trace's order
        # periodic samples implied by the period; False when something is read at each (the
        # watched variables here, the replay's timeline: the brick sets it), so that each is a row
        self.implicit = not watch
        # the rows' times [ns] and the drivetrain's motor time at each: lists, whose append is a
        # quarter of a typed array's (which parses its argument), of values that exist already
        self.times: list[int] = []
        self.motor_times: list[float] = []
        self.watched: list[float] = []  # len(watch) a row
        self.entries: list[tuple] = []
        self.snaps: list[Snapshot] = []  # the block's snapshots; an entry holds its index
        self.snap = _NO_SNAPSHOT  # the latest entry's snapshot and flags, and the latest motor time
        self.flags = list(saturated)
        self.motor_time = -1.0
        self.start_ns = self.taken_ns = 0  # the block's implied samples: start_ns, ... before taken_ns
        self.due_ns = BLOCK * period_ns  # when the implied samples fill a block
        self.carry: tuple[float, float, float, float] | None = None  # where the last block ended
        _keep_heap()

    def periodic(self, next_ns: int, t_ns: int) -> int:
        """The samples a period apart from next_ns to t_ns (the drivetrain's time, or later
        when nothing changes before the last), implied. Returns the time of the next one."""
        drive = self.drive
        if drive._snapshot is not self.snap or drive.motor_time != self.motor_time:
            self._mark(next_ns)
        self.taken_ns = next_ns + ((t_ns - next_ns) // self.period_ns + 1) * self.period_ns
        if self.taken_ns >= self.due_ns or len(self.times) >= BLOCK:
            self.flush()
        return self.taken_ns

    def row(self, t_ns: int) -> None:
        """A motor command's sample, a row at t_ns, the drivetrain's time, among implied ones
        (the rows between two of them are as many as the program's commands in a period, so
        the implied samples' `periodic` sees to the block's size)."""
        drive = self.drive
        if drive._snapshot is not self.snap or self.saturated != self.flags:
            self._entry(t_ns)
        self.times.append(t_ns)
        self.motor_time = drive.motor_time
        self.motor_times.append(self.motor_time)

    def sample(self, t_ns: int) -> None:
        """A sample at t_ns, a row of its own, with the watched values read now: every sample
        when they are not implied."""
        self.row(t_ns)
        if self.watch:
            self.watched.extend([float(get()) for get in self.watch])
        if len(self.times) >= BLOCK:
            self.flush()

    def _entry(self, t_ns: int) -> None:
        """Before the row at t_ns: an entry if its snapshot (made now if a law changed since the
        last) or its flags are new."""
        snap = self.drive.snapshot()
        if snap is not self.snap or self.saturated != self.flags:
            self._write(2 * t_ns + 1, snap, math.nan)

    def _mark(self, t_ns: int) -> None:
        """Before the implied samples from t_ns on: an entry if their snapshot or motor time is
        new (a mark)."""
        drive = self.drive
        snap = drive.snapshot()
        if snap is not self.snap or drive.motor_time != self.motor_time:
            self.motor_time = drive.motor_time
            self._write(2 * t_ns, snap, self.motor_time)

    def _write(self, key: int, snap: Snapshot, motor_time: float) -> None:
        """An entry, with its key in time order: a mark at t comes before the implied sample at
        t, which comes before a row at t (it was taken first), and so before the row's entry."""
        if snap is not self.snap:
            self.snap = snap
            self.snaps.append(snap)
        self.flags = list(self.saturated)
        self.entries.append((len(self.times), key, len(self.snaps) - 1, motor_time, *self.flags))

    def finish(self) -> None:
        """At the end of the run: the drivetrain brought to its time, as the run's results read
        it, and every sample evaluated, the last one (the end's) on the run's final pose."""
        self.drive.bring_to_present()
        columns = self._flush()
        if columns is not None:
            here = self.drive.pose_here(columns[0][-1])
            if here is not None:  # the plant was brought to the last sample (the same to round-off)
                for column, value in zip(columns[1:4], here):
                    column[-1] = value
            self.emit(columns)

    def flush(self) -> None:
        """Evaluate the pending samples into the trace."""
        columns = self._flush()
        if columns is not None:
            self.emit(columns)

    def _flush(self) -> list | None:
        """The pending samples' columns (None: there are none), and a new block after them."""
        pending = len(self.times) + (self.taken_ns - self.start_ns) // self.period_ns * self.implicit
        columns = self._columns() if pending else None
        self.times, self.motor_times, self.watched, self.entries = [], [], [], []
        self.start_ns = self.taken_ns
        self.due_ns = self.start_ns + BLOCK * self.period_ns
        # the next block goes on from the latest snapshot, flags and motor time, before all
        self.snaps = [] if self.snap is _NO_SNAPSHOT else [self.snap]
        if self.snaps:
            self.entries.append((0, -2, 0, self.motor_time, *self.flags))
        return columns

    def _rows(self) -> tuple[np.ndarray, ...]:
        """Each pending sample in order: its time [ns], its snapshot's index, the motor time and
        the flags (bit p for port p). A row takes its snapshot and flags from the latest entry
        before it, an implied sample all three from the latest record, row or entry, before it.

        The implied samples are a grid, so where each record falls among them is arithmetic:
        its grid index, the first implied sample after it (a row or its entry at t comes after
        the implied sample at t, which comes after a mark at t)."""
        entries = as_table(self.entries, _ENTRY)
        times = np.fromiter(self.times, dtype=np.int64, count=len(self.times))
        row_mt = np.fromiter(self.motor_times, dtype=np.float64, count=len(self.times))
        before = entries[:, 0].astype(np.int64)  # entry e comes before row before[e]
        entry_flags = entries[:, 4] + 2.0 * entries[:, 5] + 4.0 * entries[:, 6]
        # each row's entry: the last of those before it (their count up to it, less one)
        latest = np.cumsum(np.bincount(before, minlength=len(times) + 1))[:len(times)] - 1
        row_snap, row_flags = entries[:, 2].take(latest), entry_flags.take(latest)
        n = (self.taken_ns - self.start_ns) // self.period_ns if self.implicit else 0
        if not n:
            return times.astype(np.float64), row_snap, row_mt, row_flags
        start, period = self.start_ns, self.period_ns
        row_grid = np.clip((times - start) // period + 1, 0, n)
        keys = entries[:, 1].astype(np.int64)  # 2 t for a mark, 2 t + 1 for a row's entry
        entry_grid = np.clip((keys // 2 - start) // period + keys % 2, 0, n)
        # the records, entries and rows, in the order they were written (and so of their grid)
        at_entry = before + np.arange(len(entries))
        at_row = np.arange(len(times)) + latest + 1
        records = len(entries) + len(times)
        grid, snap, motor_time, flags = np.empty(records, dtype=np.int64), *np.empty((3, records))
        grid[at_entry], snap[at_entry], motor_time[at_entry], flags[at_entry] = (
            entry_grid, entries[:, 2], entries[:, 3], entry_flags)
        grid[at_row], snap[at_row], motor_time[at_row], flags[at_row] = row_grid, row_snap, row_mt, row_flags
        source = np.cumsum(np.bincount(grid, minlength=n + 1))[:n] - 1  # each implied sample's record
        # in order: the rows after the implied samples before them, the implied ones in between
        order = np.empty(len(times) + n, dtype=np.int64)
        order[np.arange(len(times)) + row_grid] = np.arange(len(times))
        rows_before = np.cumsum(np.bincount(row_grid, minlength=n + 1))[:n]
        order[np.arange(n) + rows_before] = len(times) + np.arange(n)
        implied = start + period * np.arange(n, dtype=np.int64)
        return tuple(np.concatenate(pair).take(order) for pair in (
            (times, implied), (row_snap, snap.take(source)), (row_mt, motor_time.take(source)),
            (row_flags, flags.take(source))))

    def _columns(self) -> list:
        """The pending samples as the trace's columns, numpy arrays (the powers and the watched
        variables with the types they were given: whole numbers stay integers)."""
        t_ns, which, motor_time, flags = self._rows()
        flags = flags.astype(np.int8)
        t = t_ns / 1e9
        # a snapshot's rows follow each other (the drivetrain never returns to one)
        which = which.astype(np.int64)  # each row's snapshot
        snaps = self.snaps
        self.drive.settle_plant()  # the snapshots' poses, worked out with the plant's pending pieces
        points = as_table([snap.point for snap in snaps], _FIELDS).T  # a field a line
        laws = self.drive.laws(snaps, points.T).T  # (w_ss, a, tau) a line each, ports then wheels
        lengths = np.bincount(which, minlength=len(snaps))  # each snapshot's rows, one after another
        motor_t0 = points[0].repeat(lengths)
        s, s_plant = t - motor_t0, t - points[1].repeat(lengths)
        # each row's step starts at the row before in its snapshot (the last block's last for the
        # first, if it goes on in it), or where a motor was brought forward since
        first = np.empty(len(t), dtype=bool)
        first[0] = True
        np.not_equal(which[1:], which[:-1], out=first[1:])
        before, before_plant = np.roll(s, 1), np.roll(s_plant, 1)
        carry = self.carry if which[0] == 0 else None
        if carry is not None:
            before_plant[0], before[0] = carry[:2]
            first[0] = False
        before[first], before_plant[first] = 0.0, 0.0
        since = np.maximum(before, motor_time - motor_t0)
        c, b = self.geometry
        wheels = 3 * PORTS
        pose = poses(points[2:5], laws[wheels:wheels + 3], laws[wheels + 3:], lengths, s_plant,
                     before_plant, c, b, None if carry is None else carry[2:])
        self.carry = (s_plant[-1], s[-1], pose[0][-1], pose[1][-1]) if which[-1] == len(snaps) - 1 else None
        # int64 unless one is a float
        powers = np.array([snap.powers for snap in snaps]).T.repeat(lengths, axis=1)
        columns: list = [t, *pose]
        for p in range(PORTS):
            state = points[_POINT + PORT_FIELDS * p:][:PORT_FIELDS]  # angle, speed, direction, zero, offset
            speed, encoder = port_columns(*state[:2], *laws[3 * p:3 * p + 3], *state[2:], lengths, s, since,
                                          self.quantised)
            columns += [powers[p], speed, encoder, (flags >> p) & 1]
        if self.watch:
            watched = np.array(self.watched, dtype=float).reshape(-1, len(self.watch))
            columns += list(watched.T)
        return columns
