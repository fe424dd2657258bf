"""Traces of a run: a row per sample period and a row at every motor command.

Columns, in order (the CSV header names each with its unit):
    t [s], x [m], y [m], theta [rad]            time and the robot's pose (standard frame)
    power_A [%], speed_A [rad/s], encoder_A [deg], saturated_A [0/1], then the same for B and C:
        the applied power after clamping, the shaft speed, the encoder count, and 1 when the
        last command on the port asked for more than +-100
    one column per watched program variable, named as in the program, in the program's units
        (`x (program)` for a variable named like one of the columns above)
A row at a motor command shows the state just after the command. The file is plain CSV with a
single header line; whole numbers are written as such and the others with up to 9 significant
digits (`%.9g`), which is deterministic, so two runs of the same program give the same bytes.
(A column that holds both is written all with `%.9g`, the same text for whole numbers under 1e9.)

This module owns the format both ways: `Trace.read_csv` reads what `Trace.write_csv` writes (the
values as written) and any CSV like it, such as a log from a real robot: a header naming at least
t, x, y and theta (units in brackets optional), then rows of numbers.
"""

from __future__ import annotations

import csv
import io
import math
from array import array
from pathlib import Path
from typing import Callable, Iterable, Sequence, TextIO

import numpy as np

from nxtemu.brick.trace_samples import DeferredSamples, Snapshots
from nxtemu.errors import InputError, Loc
from nxtemu.outputs import write_text
from nxtemu.robot.config import PORTS

PORT_LETTERS = "ABC"
# A trace file read back (compare --traces): 1,000,000 samples of the widest trace fit in it.
MAX_TRACE_CHARS = 256 * 1024 * 1024
POSE_COLUMNS = ("t [s]", "x [m]", "y [m]", "theta [rad]")
MOTOR_FIELDS = (("power", "%"), ("speed", "rad/s"), ("encoder", "deg"), ("saturated", "0/1"))
_WIDER = "biqd"  # a column's typecodes, narrowest first: 1, 4, 8-byte integers, doubles
_BLOCK = 4096  # rows formatted at once when a trace is written
# each typecode's numpy dtype, and the range of the integer ones
_DTYPES = {code: np.dtype(kind) for code, kind in
           (("b", np.int8), ("i", np.intc), ("q", np.longlong), ("d", np.float64))}
_INT_RANGES = {code: (int(np.iinfo(_DTYPES[code]).min), int(np.iinfo(_DTYPES[code]).max)) for code in "biq"}
# the integer dtypes each code holds every value of: an array of one needs no range check
_INTEGERS = (np.int8, np.int16, np.int32, np.int64, np.uint8, np.uint16, np.uint32, np.uint64)
_HELD = {code: frozenset([np.dtype(np.bool_)] + [
    np.dtype(kind) for kind in _INTEGERS
    if _INT_RANGES[code][0] <= np.iinfo(kind).min and np.iinfo(kind).max <= _INT_RANGES[code][1]])
    for code in "biq"}


def column_names(watch: list[str]) -> list[str]:
    """The header: the fixed columns, then the watched variables. A variable named like a fixed
    column (an odometry program's `x`, `y`, `theta`) is headed `x (program)`, so each column
    keeps a key of its own in `Trace.arrays()`."""
    names = list(POSE_COLUMNS)
    for letter in PORT_LETTERS:
        names += [f"{name}_{letter} [{unit}]" for name, unit in MOTOR_FIELDS]
    fixed = {_key(name) for name in names}
    return names + [f"{name} (program)" if name in fixed else name for name in watch]


def _key(column: str) -> str:
    """A column's name without its unit: `x [m]` -> `x`."""
    return column.split(" [", 1)[0].strip()


POSE_KEYS = tuple(_key(name) for name in POSE_COLUMNS)  # t, x, y, theta: what every trace has


def port_letter(port: str) -> str:
    """"motorB" -> "B", the suffix of the trace's motor columns."""
    return PORT_LETTERS[PORTS.index(port)]


class Trace:
    """The header's columns (with their units) and the rows, each a value per column.

    Stored by column, each in a typed array (`array.array`) as narrow as its values allow:
    whole numbers in 1, 4 or 8 bytes, the others as doubles; a column is widened, once, when a
    value does not fit. A run's trace (pose and speeds as doubles, powers, encoders and flags as
    small integers) takes about 80 bytes a row, and `rows` gives back the values with the types
    they were given (whole numbers as int, the others as float)."""

    def __init__(self, columns: list[str], rows: Iterable[Sequence[float]] = ()):
        self.columns = list(columns)
        self._data = [array("b") for _ in self.columns]
        for row in rows:
            self.append(row)

    def append(self, row: Sequence[float]) -> None:
        for i, (column, value) in enumerate(zip(self._data, row)):
            try:
                column.append(value)
            except (TypeError, OverflowError):
                self._widen(i, value)

    def extend(self, columns: Sequence[list | np.ndarray]) -> None:
        """Rows given by column, a list of values or a numpy array of numbers each: the same as
        appending them row by row (an array's floats widen its column to doubles, its integers
        to what holds them)."""
        for i, values in enumerate(columns):
            if isinstance(values, np.ndarray):
                self._extend_array(i, values)
                continue
            column = self._data[i]
            length = len(column)
            try:
                column.extend(values)
            except (TypeError, OverflowError):
                del column[length:]
                self._widen(i, values)

    def _extend_array(self, i: int, values: np.ndarray) -> None:
        """Column i extended by an array: widened first to what holds its values (a column of
        doubles, or of a code that holds every value of the array's integer dtype, as a
        trace's flags in int8, needs no look at them)."""
        if not len(values):
            return
        column = self._data[i]
        if values.dtype.kind == "f":
            code = "d"
        elif column.typecode == "d" or values.dtype in _HELD[column.typecode]:
            code = column.typecode
        else:
            low, high = int(np.minimum.reduce(values)), int(np.maximum.reduce(values))
            code = next(c for c in _WIDER
                        if c == "d" or _INT_RANGES[c][0] <= low and high <= _INT_RANGES[c][1])
        if code != column.typecode and _WIDER.index(code) > _WIDER.index(column.typecode):
            column = self._data[i] = array(code, column)
        column.frombytes(memoryview(np.ascontiguousarray(values, dtype=_DTYPES[column.typecode])).cast("B"))

    def _widen(self, i: int, value: float | list) -> None:
        """Widen column i to the narrowest code that holds it and `value` (or a list of them)."""
        column = self._data[i]
        values = value if isinstance(value, list) else [value]
        for code in _WIDER[_WIDER.index(column.typecode) + 1:]:
            try:
                wider = array(code, column)
                wider.extend(values)
            except (TypeError, OverflowError):
                continue
            self._data[i] = wider
            return
        raise TypeError(f"a trace value must be a number, not {value!r}")

    def __len__(self) -> int:
        return len(self._data[0]) if self._data else 0

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Trace) and self.columns == other.columns and self.rows == other.rows

    def __repr__(self) -> str:
        return f"Trace({len(self.columns)} columns, {len(self)} rows)"

    @property
    def rows(self) -> list[tuple[float, ...]]:
        """The rows, each a tuple of a value per column (a new list at each call)."""
        return list(zip(*self._data))

    def arrays(self) -> dict[str, np.ndarray]:
        """Each column as a numpy array, keyed by its name without the unit (`t`, `x`,
        `power_B`, a watched variable's name)."""
        return {_key(name): np.array(column, dtype=float) for name, column in zip(self.columns, self._data)}

    def to_csv(self) -> str:
        out = io.StringIO()
        self._write(out)
        return out.getvalue()

    def write_csv(self, path: str | Path) -> None:
        write_text(path, self.to_csv())

    def _write(self, out: TextIO) -> None:
        """The header, then the rows in blocks: one %-template formats a whole row (integers as
        such, the others as `%.9g`), and no more than a block is held as text at once."""
        out.write(",".join(self.columns) + "\n")
        template = ",".join("%.9g" if column.typecode == "d" else "%d" for column in self._data) + "\n"
        for start in range(0, len(self), _BLOCK):
            block = zip(*(column[start:start + _BLOCK] for column in self._data))
            out.write("".join([template % row for row in block]))

    @classmethod
    def from_csv(cls, text: str, name: str = "the trace") -> Trace:
        """The trace in `text` (see the module docstring); InputError naming `name` and the line
        for anything else."""
        try:
            lines = list(csv.reader(io.StringIO(text, newline="")))
        except csv.Error as error:
            raise InputError(f"{name} is not a CSV text file: {error}") from None
        if not lines:
            raise InputError(f"{name}: empty; expected a trace with a header line (t [s], x [m], ...)")
        columns = [column.strip() for column in lines[0]]
        keys = [_key(column) for column in columns]
        missing = [key for key in POSE_KEYS if key not in keys]
        if missing:
            raise InputError(f"{name}:1: not a trace: no column {', '.join(missing)} in the header "
                             f"(expected {', '.join(POSE_COLUMNS)}, ... as nxtemu run --trace writes)")
        rows = []
        for number, row in enumerate(lines[1:], start=2):
            if not row:
                continue
            if len(row) != len(columns):
                raise InputError(f"{name}:{number}: {len(row)} values for {len(columns)} columns")
            values = tuple(_value(name, number, row, i) for i in range(len(row)))
            rows.append(values)
        times = [row[keys.index("t")] for row in rows]
        if any(later < earlier for earlier, later in zip(times, times[1:])):
            raise InputError(f"{name}: the times (t) go backwards")
        return cls(columns, rows)

    @classmethod
    def read_csv(cls, path: str | Path) -> Trace:
        """The trace in the file at `path`, as `from_csv` reads it."""
        try:
            with open(path, newline="", encoding="utf-8") as handle:
                text = handle.read(MAX_TRACE_CHARS + 1)
        except OSError as error:
            raise InputError(f"cannot read {path}: {error.strerror}") from None
        except UnicodeDecodeError as error:
            raise InputError(f"{path} is not a CSV text file: {error}") from None
        if len(text) > MAX_TRACE_CHARS:
            raise InputError(f"larger than {MAX_TRACE_CHARS // 1024 // 1024} MB, the most a trace file "
                             "may be (docs/limits.md)", Loc(str(path), 1, 1))
        return cls.from_csv(text, str(path))


class TraceRecorder:
    """Takes samples from the brick as the clock passes each multiple of the period: a row of
    the state read at once (`record`), or, once `defer` has been called, drivetrain snapshots
    evaluated later with the others of their block (`deferred`, nxtemu.brick.trace_samples)."""

    def __init__(self, period_ns: int, watch: list[tuple[str, Callable[[], float]]]):
        if period_ns <= 0:
            raise ValueError("the trace period must be positive")
        self.period_ns = period_ns
        self.next_ns = 0
        self.watch = watch
        self._trace = Trace(column_names([name for name, _ in watch]))
        self.deferred: DeferredSamples | None = None

    @property
    def trace(self) -> Trace:
        """The run's trace, read once it has ended: every sample taken evaluated."""
        if self.deferred is not None:
            self.deferred.finish()
        return self._trace

    def defer(self, drive: Snapshots, wheel_radius: float, axle_length: float, quantised: bool,
              saturated: list[bool]) -> None:
        """Take samples as snapshots of `drive` from now on (with its geometry and encoders,
        and the motor ports' saturation flags)."""
        self.deferred = DeferredSamples(drive, self.period_ns, wheel_radius, axle_length, quantised,
                                        [get for _, get in self.watch], saturated, self._trace.extend)

    def record(self, t_ns: int, pose, motors: list[tuple[int, float, int, bool]]) -> None:
        row: list[float] = [t_ns / 1e9, pose.x, pose.y, pose.theta]
        for power, speed, encoder, saturated in motors:
            row += [power, speed, encoder, int(saturated)]
        row += [float(get()) for _, get in self.watch]
        self._trace.append(row)


# No robot's trace holds a larger value (encoder counts are 32-bit); beyond it the metrics' own
# arithmetic would overflow.
MAX_TRACE_VALUE = 1e12


def _value(name: str, number: int, row: list[str], i: int) -> float:
    """The i-th value of a row, or a located InputError (file:line:column of the value)."""
    loc = Loc(name, number, 1 + sum(len(v) + 1 for v in row[:i]))
    try:
        value = float(row[i])
    except ValueError:
        raise InputError(f"not a number: {row[i][:40]!r}", loc) from None
    if not math.isfinite(value) or abs(value) > MAX_TRACE_VALUE:
        raise InputError(f"{row[i][:40]!r} is not a finite value within +-{MAX_TRACE_VALUE:g}", loc)
    return value
