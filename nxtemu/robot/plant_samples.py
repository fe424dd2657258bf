"""The motors' and the plant's state at many instants of pieces of constant power at once.

A trace samples the run every period, and at each motor command; bringing the motors and the
plant to each sample (nxtemu.brick.drivetrain) would cost a piece of integration per sample and
change where the run's own pieces begin. Instead the drivetrain hands the trace snapshots of
its state (first-order motors and first-order wheels, which have closed forms: nxtemu.robot.motor,
nxtemu.robot.plant), and the samples are evaluated here, a block of rows at a time, with numpy:
the same formulas as Motor.advance's direct path and DiffDrive.advance. A transient is followed
until its remaining angle falls below SETTLED_RAD, as the motor drops it; from then on a motor
turns at constant speed and the robot moves on an exact arc (both worked out from the instant
the transient is gone, once a snapshot), so a robot at rest or driving steadily costs a few
operations a row. While a transient lasts, the motors' states and the heading are closed forms
from the snapshot, and x and y add up each sample's step from the one before (Gauss-Legendre),
as the plant would if brought to each sample. The values agree with stepwise evaluation to
round-off.

The arguments come in two kinds: a snapshot's values (its state and its laws), an array with a
value a snapshot, and a row's, an array with a value a row: `s` (the time since its snapshot
[s]: a row with s == 0 is the snapshot's state itself, as a sample taken there reads it) and
`since` (where the step to the row starts: the row before in the same snapshot, or later if the
motors were brought forward between). A snapshot's rows follow each other, in the snapshots'
order: `lengths` holds how many each has, and a snapshot's value is repeated over its rows
(numpy's repeat, several times cheaper than a gather by each row's snapshot).
"""

from __future__ import annotations

import numpy as np

from nxtemu.robot.motor import SETTLED_RAD

# Gauss-Legendre with 4 nodes on panels of at most a quarter of a time constant and an eighth of a
# radian of turn: the rule's error, h^9 (4!)^4 / (9 (8!)^3) times the integrand's 8th derivative,
# is below 1e-17 m a panel for the paper's robot, under the round-off of a pose. A sample's step
# is mostly the 10 ms of a trace period, one such panel (the plant's DiffDrive spans a whole
# time constant with 8 nodes, for the long pieces between program events).
_NODES, _WEIGHTS = np.polynomial.legendre.leggauss(4)
MAX_TRANSIENT_PER_PANEL = 0.25  # time constants a panel may span
MAX_TURN_PER_PANEL = 0.125  # rad of heading change a panel may span


def _safe(a, tau):
    """tau where there is a transient, 1 where there is none (a == 0, tau may be 0 or inf), so
    that the formulas below need no branch: with a == 0 they give w_ss * s and w_ss."""
    return np.where(a != 0.0, tau, 1.0)


def settle_times(a, tau):
    """Segment.settles from 0, tau made _safe: when each transient's remaining angle falls below
    SETTLED_RAD (0 without one)."""
    remaining = np.maximum(np.abs(a) * tau, SETTLED_RAD)
    return tau * np.log(remaining / SETTLED_RAD)


def _lag(x, decay):
    """x - (1 - exp(-x)) >= 0, as nxtemu.robot.motor's, from decay = exp(-x) (numpy's exp is
    vectorised, its expm1 is not): above 1e-3 the lag is over 5e-7, so exp's absolute error
    of 1e-16 leaves it positive and right to 2e-10 of itself, far below a count; below, the
    series (the few rows just after a snapshot)."""
    lag = x + (decay - 1.0)
    small = x < 1e-3
    if small.any():
        x = x[small]
        lag[small] = x * x * (0.5 - x * (1 / 6 - x * (1 / 24 - x / 120)))
    return lag


def _angle(w_ss, a, tau, s, decay=None):
    """Segment.angle from 0, tau made _safe: the angle turned by w_ss + a exp(-s/tau) (decay,
    if given, is that exp)."""
    x = s / tau
    return (w_ss + a) * s - a * tau * _lag(x, np.exp(-x) if decay is None else decay)


def counts(angle, direction, zero, offset, quantised: bool):
    """Motor.encoder at these angles: the count, or exact degrees (+ 0, as the motor's)."""
    degrees = direction * np.degrees(angle - zero)
    return np.floor(degrees + offset + 1e-9).astype(np.int64) if quantised else degrees + 0


def port_columns(angle0, speed0, w_ss, a, tau, direction, zero, offset, lengths, s, since,
                 quantised: bool) -> tuple[np.ndarray, np.ndarray]:
    """First-order motors' speeds and encoder counts in the program's direction at each row, a
    line a port: each from its snapshot's angle0 and speed0 toward w_ss with time constant tau,
    a = speed0 - w_ss (0 once settled: Segment.approach), seen through the port's direction,
    encoder zero and offset (Motor.encoder; exact degrees unless `quantised`). The snapshots'
    values come a line a port (the ports side by side, so that numpy's calls serve all).

    A motor brought to each sample and event drops its transient once it starts a step from
    `since` past the transient's settling time (Motor.advance), and from then on turns at
    w_ss exactly: from the angle it has there, worked out once a snapshot, so that a motor
    that has stopped holds one count. A motor at rest with nothing to drive it stays as it is.
    Rows that hold their snapshot's point or its stop take it from a table of a value a
    snapshot; the others are worked out."""
    still = (a == 0.0) & (speed0 == 0.0) & (w_ss == 0.0)  # Motor.advance: unmoved
    if still.all():  # nothing on any port
        return ((direction * speed0).repeat(lengths, axis=1),
                counts(angle0, direction, zero, offset, quantised).repeat(lengths, axis=1))
    tau = _safe(a, tau)
    settle = settle_times(a, tau)
    settled = angle0 + _angle(w_ss, a, tau, settle) + 0.0  # where the transient is gone
    moving = (s > 0.0) & ~still.repeat(lengths, axis=1)
    late = since >= settle.repeat(lengths, axis=1)
    held = moving & late & (w_ss == 0.0).repeat(lengths, axis=1)  # stopped: at `settled` from then on
    # each row's value in a table of the points, then the stops, a port after another: flat
    cells = w_ss.size
    index = np.arange(cells).reshape(w_ss.shape).repeat(lengths, axis=1) + cells * held

    def both(first, then):
        return np.concatenate((first, then), axis=None)

    twice = both(direction, direction)
    speed = (twice * both(speed0, w_ss + 0.0)).take(index)
    encoder = counts(both(angle0, settled), twice, both(zero, zero), both(offset, offset), quantised)
    encoder = encoder.take(index)
    rows = np.flatnonzero(moving & ~held)  # flat, a port's rows after another's
    if not len(rows):
        return speed, encoder
    snap, t = index.take(rows), s.take(rows % len(s))  # (not held: its snapshot's cell)
    angle0, settled, settle, zero, offset, direction = (
        v.take(snap) for v in (angle0, settled, settle, zero, offset, direction))
    w, a, tau = w_ss.take(snap), a.take(snap), tau.take(snap)
    decay = np.exp(-t / tau)  # -t / tau is -(t / tau), bit for bit
    steady = late.take(rows)
    angle = np.where(steady, settled + w * (t - settle), angle0 + _angle(w, a, tau, t, decay))
    turning = np.where(steady, w + 0.0 * t, w + a * decay)
    speed.put(rows, direction * turning)
    encoder.put(rows, counts(angle, direction, zero, offset, quantised))
    return speed, encoder


def _sinc(u):
    small = np.abs(u) < 1e-4
    return np.where(small, 1.0 - u * u / 6.0, np.sin(u) / np.where(small, 1.0, u))


def _arcs(x, y, theta, wl, wr, h, c: float, b: float) -> tuple[np.ndarray, ...]:
    """The pose h after (x, y, theta) on the exact arc of ground speeds wl and wr (DiffDrive._arc)."""
    turn = c * (wr - wl) / b * h
    chord = c * (wl + wr) / 2.0 * h * _sinc(turn / 2.0)
    middle = theta + turn / 2.0
    return x + chord * np.cos(middle), y + chord * np.sin(middle), theta + turn


def poses(pose0, left, right, lengths, s, since, c: float, b: float,
          carry: tuple[float, float] | None = None) -> tuple:
    """The pose at each row, x, y and theta, from its snapshot's pose0 = (x0, y0, theta0) while
    the wheels' ground speeds follow left = (w_ss, a, tau) and right (first-order, as
    DiffDrive.advance scales them), on a robot of wheel radius c and axle b.

    While a transient lasts the heading is closed form, and x and y add up the rows' steps in
    turn, each from `since` (the row before in the same snapshot, 0 for its first), as the plant
    would if brought to each row, so that a long transient costs a panel or two a row, not its
    length. The sums start from the snapshot's x0 and y0, or, for the first row if it goes on
    from a row before its block (since > 0), from `carry`, the (x, y) there. Once both
    transients are gone the robot is on an exact arc, from its pose at that instant (worked out
    once a snapshot). Also returns `onward`, the carry of a block that goes on from the last
    row: its (x, y), or, once its snapshot's transient is gone, the (x, y) where it went, as the
    rows after are on the arc from there (not from the last row, which is on it already)."""
    (x0, y0, theta0), (wl, al, tl), (wr, ar, tr) = pose0, left, right
    still = (wl == 0.0) & (wr == 0.0) & (al == 0.0) & (ar == 0.0)
    tl, tr = _safe(al, tl), _safe(ar, tr)
    wheels = (wl, al, tl, wr, ar, tr)
    settle = np.maximum(settle_times(al, tl), settle_times(ar, tr))
    moving = (s > 0.0) & ~still.repeat(lengths)
    late = moving & (s >= settle.repeat(lengths))
    index = np.arange(len(lengths)).repeat(lengths)  # each row's snapshot
    at = np.flatnonzero(late)
    there = index.take(at)
    # the snapshots whose transients end in this block, and each one's first row after: a step
    # to where the transient ends goes before that row (from the row before it, as the plant
    # would cut its step there), and the rows after are on an arc from the pose there
    ends = np.append(True, there[1:] != there[:-1]) if len(at) else np.zeros(0, dtype=bool)
    gone, ends = there[ends], at[ends]
    rows = np.flatnonzero(moving & ~late)
    steps = len(rows) + len(gone)
    star = np.empty((3, len(x0)))
    if steps:
        # the transient's steps, the rows' and (in order among them) those to the ends
        to_end = np.searchsorted(rows, ends) + np.arange(len(ends))
        of_row = np.ones(steps, dtype=bool)
        of_row[to_end] = False
        snap, t, t0 = np.empty(steps, dtype=np.int64), np.empty(steps), np.empty(steps)
        snap[of_row], t[of_row], t0[of_row] = index.take(rows), s.take(rows), since.take(rows)
        snap[to_end], t[to_end], t0[to_end] = gone, settle.take(gone), since.take(ends)
        near = tuple(w.take(snap) for w in wheels)
        qx, qy = _quadrature(t0, t, theta0.take(snap), near, c, b)
        first = t0 == 0.0
        first[0] = True
        starts = _complex(x0, y0).take(snap)
        if t0[0] > 0.0:  # the first step goes on from the block before
            starts[0] = complex(*carry)
        xy = _chain(starts, _complex(qx, qy), first)
        heading = _heading(theta0.take(snap), near, t, c / b)
        star[:, gone] = xy.real[to_end], xy.imag[to_end], heading[to_end]
    # each row from its snapshot's pose (+ 0.0, as a plant brought to it adds, but at the
    # snapshot's instant), or, once its transient is gone, from the pose there: held if it has
    # stopped (an arc of 0), on an arc otherwise. The held rows are the ends of their
    # snapshots' rows, so one repeat of the two poses of each snapshot fills them.
    rest = (wl == 0.0) & (wr == 0.0)
    stopped = rest.take(there)
    held = np.bincount(there[stopped], minlength=len(lengths)) if stopped.any() else None
    at_rest = np.where(s > 0.0, 0.0, -0.0)
    if held is None:
        x, y, theta = (v.repeat(lengths) + at_rest for v in (x0, y0, theta0))
    else:
        table, spans = np.empty((3, 2 * len(lengths))), np.empty(2 * len(lengths), dtype=np.int64)
        table[:, 0::2], table[:, 1::2] = (x0, y0, theta0), star
        spans[0::2], spans[1::2] = lengths - held, held
        x, y, theta = (v.repeat(spans) + at_rest for v in table)
        at, there = at[~stopped], there[~stopped]
    if steps:
        x[rows], y[rows], theta[rows] = xy.real[of_row], xy.imag[of_row], heading[of_row]
    if len(at):
        x[at], y[at], theta[at] = _arcs(*star.take(there, axis=1), wl.take(there), wr.take(there),
                                        s.take(at) - settle.take(there), c, b)
    # (a block going on after the end: its first row's step to the end is empty, so the pose
    # there is this one again, + 0)
    onward = (star[0, index[-1]], star[1, index[-1]]) if late[-1] else (x[-1], y[-1])
    return x, y, theta, onward


# Runs of rows are added up in tables, one for the runs of each class of length (a table's
# width at most 8 times its runs' lengths, so a table holds at most 8 values a row); a longer
# run on its own.
_RUN_CLASSES = np.array((8, 64, 512))


def _complex(x, y):
    """x + 1j y, each part exactly x and y (with the sign of a zero: 1j * y would add 0.0 * y)."""
    z = np.empty(len(x), dtype=complex)
    z.real, z.imag = x, y
    return z


def _chain(start, steps, first):
    """start + steps[0] + steps[1] + ... added in turn over each run of rows from a `first`
    (which holds the run's start), the sum after each step: x + 1j y (a complex sum adds each
    part on its own, as the plant adds x and y). The runs of each class of length are laid side
    by side in a table of their own, a column a run (its start, then its steps down it), so that
    one cumsum down a table adds each run in its order; a longer run is a column of its own. The
    tables share one buffer, which the steps go into and the sums come out of in a call each."""
    heads = np.flatnonzero(first)
    lengths = np.diff(heads, append=len(steps))
    classes = len(_RUN_CLASSES)
    kind = np.searchsorted(_RUN_CLASSES, lengths)  # each run's class (`classes`: a longer run)
    alone = kind == classes
    kind[alone] = classes + np.arange(np.count_nonzero(alone))  # a class of its own each
    runs = np.bincount(kind)
    tallest = np.zeros(len(runs), dtype=np.int64)
    np.maximum.at(tallest, kind, lengths + 1)
    sizes = tallest * runs
    # a run's column in its class's table; its start's cell in the buffer, its steps' below it
    column = np.empty(len(heads), dtype=np.int64)
    column[np.argsort(kind, kind="stable")] = np.arange(len(heads)) - (np.cumsum(runs) - runs).repeat(runs)
    origin = (np.cumsum(sizes) - sizes).take(kind) + column
    run = np.cumsum(first) - 1  # each step's run
    cell = origin.take(run) + (np.arange(len(steps)) - heads.take(run) + 1) * runs.take(kind.take(run))
    buffer = np.zeros(int(sizes.sum()), dtype=complex)
    buffer[origin] = start.take(heads)
    buffer[cell] = steps
    at = 0
    for count, size in zip(runs.tolist(), sizes.tolist()):
        if count:
            table = buffer[at:at + size].reshape(-1, count)
            np.cumsum(table, axis=0, out=table)
            at += size
    return buffer.take(cell)


def _heading(theta0, wheels, t, k: float):
    """theta0 + c/b (right angle - left angle), as DiffDrive.advance turns the robot."""
    wl, al, tl, wr, ar, tr = wheels
    return theta0 + k * (_angle(wr, ar, tr, t) - _angle(wl, al, tl, t))


def _quadrature(t0, t1, theta0, wheels, c: float, b: float) -> tuple[np.ndarray, np.ndarray]:
    """x and y increments over [t0, t1] of each row, by Gauss-Legendre on panels limited in turn
    and in tau as DiffDrive._quadrature's (4 nodes on shorter panels); rows are grouped by their
    number of panels."""
    qx, qy = np.zeros(t0.shape), np.zeros(t0.shape)
    some = np.flatnonzero(t1 > t0)
    if not len(some):
        return qx, qy
    t0, t1, theta0 = t0[some], t1[some], theta0[some]
    wl, al, tl, wr, ar, tr = (w[some] for w in wheels)
    span = t1 - t0
    # an exponential is monotone, so no speed is faster than at the start (w_ss + a) or the end (w_ss)
    fastest = (np.maximum(np.abs(wl + al), np.abs(wl)) + np.maximum(np.abs(wr + ar), np.abs(wr)))
    limit = np.full(span.shape, np.inf)
    limit = np.where(al != 0.0, np.minimum(limit, MAX_TRANSIENT_PER_PANEL * tl), limit)
    limit = np.where(ar != 0.0, np.minimum(limit, MAX_TRANSIENT_PER_PANEL * tr), limit)
    turn_limit = MAX_TURN_PER_PANEL * b / (c * np.where(fastest > 0.0, fastest, 1.0))
    limit = np.where(fastest > 0.0, np.minimum(limit, turn_limit), limit)
    panels = np.maximum(1.0, np.ceil(span / limit)).astype(np.int64)
    weights = _WEIGHTS * (c / 2.0)
    fewest, most = int(panels.min()), int(panels.max())
    for n in range(fewest, most + 1) if most - fewest < 4 else np.unique(panels).tolist():
        rows = slice(None) if fewest == most else np.flatnonzero(panels == n)
        if not isinstance(rows, slice) and not len(rows):
            continue
        width = span[rows] / n
        half = 0.5 * width
        # each row's nodes, n * 4 of them (panel midpoints plus the Gauss-Legendre offsets): a line
        # a node and a column a row for a panel or two (numpy's loops then run along the rows), a
        # line a row for more (steps long against a time constant, mostly few rows). Either way
        # a row's nodes are summed in their order, whatever the rows beside it.
        t = (t0[rows] + ((np.arange(n) + 0.5)[:, None] * width)[:, None, :]
             + _NODES[None, :, None] * half).reshape(-1, len(width))
        lines = n <= 2
        if not lines:
            t = np.ascontiguousarray(t.T)

        def per(v):
            """A row's value, for each of its nodes."""
            return v[rows] if lines else v[rows][:, None]

        # at the nodes each wheel's angle and speed come from one exp (the left wheel's serves
        # the right's where their time constants are the same): the angle as
        # w t + a tau (1 - exp(-t/tau)), which only the heading needs (a count would need _lag)
        w_l, a_l, tau_l, w_r, a_r, tau_r = (per(v) for v in (wl, al, tl, wr, ar, tr))
        decay_l = np.exp(-t / tau_l)
        other = np.flatnonzero(tl[rows] != tr[rows])
        decay_r = decay_l.copy() if len(other) else decay_l
        if len(other):
            by_row, t_rows = (decay_r.T, t.T) if lines else (decay_r, t)
            by_row[other] = np.exp(-t_rows[other] / tr[rows][other][:, None])
        turned = (w_r * t + (a_r * tau_r) * (1.0 - decay_r)) - (w_l * t + (a_l * tau_l) * (1.0 - decay_l))
        speed = (w_l + a_l * decay_l) + (w_r + a_r * decay_r)
        theta = per(theta0) + (c / b) * turned
        weighted = (np.tile(weights, n)[:, None] if lines else np.tile(weights, n)) * speed
        total = _down if lines else _along
        qx[some[rows]] = half * total(weighted * np.cos(theta))
        qy[some[rows]] = half * total(weighted * np.sin(theta))
    return qx, qy


def _down(v):
    """The sum down each column of v, a line added after another: numpy's sum(axis=0) does so
    for two columns or more, but a column alone is a 1-d sum to it, paired for 8 values or more
    (a row alone in its group, or not, would differ in round-off)."""
    total = v[0].copy()
    for line in v[1:]:
        total += line
    return total


def _along(v):
    """The sum along each line of v (numpy's pairwise sum of a line, whatever the lines beside it)."""
    return v.sum(axis=1)
