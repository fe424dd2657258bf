"""Many pieces of the plant's motion integrated at once, with numpy, as DiffDrive.advance does
them one at a time.

The drivetrain records a piece at every power change and integrates the pieces only when
something reads the pose (nxtemu.brick.drivetrain): a program that reads no sensor integrates
its whole run here, in one go, instead of ~30 Python operations a quadrature node at each
change. Each piece is one first-order segment a wheel (Segment.approach), the shaft's
(w_ss, a, tau) and its ground gain. The arithmetic is DiffDrive.advance's, element by element
in the same order: the cuts at the transients' ends, arcs once both have settled, Gauss-Legendre
panels otherwise, and the sums taken in order (cumsum adds one term after another, as the
scalar loop does), so where numpy's exp, expm1, sin and cos are the C library's (on this
project's machines they are, bit for bit) the poses are the scalar path's exactly; elsewhere
they agree to round-off.
"""

from __future__ import annotations

import struct
from itertools import chain

import numpy as np

from nxtemu.robot.motor import SETTLED_RAD
from nxtemu.robot.plant import _NODE_WEIGHTS, MAX_TRANSIENT_PER_PANEL, MAX_TURN_PER_PANEL
from nxtemu.robot.pose import Pose

_NODES = np.array([node for node, _ in _NODE_WEIGHTS])
_WEIGHTS = np.array([weight for _, weight in _NODE_WEIGHTS])
# a piece: dt, then w_ss, a, tau and the ground gain of the left wheel, then the right's, then
# the two slips (for DiffDrive.advance, which works the gains out itself)
FIELDS = 11


def as_table(rows: list, width: int, dtype: type = np.float64) -> np.ndarray:
    """Rows of `width` numbers (tuples or lists) as an array, a line each (as_column)."""
    return as_column(chain.from_iterable(rows), len(rows) * width, dtype).reshape(-1, width)


def as_column(values, count: int, dtype: type = np.float64) -> np.ndarray:
    """`count` Python numbers (an iterable; integers for np.int64) as a numpy array: packed
    into it by struct, at a third to a half of the cost of np.fromiter (which goes through
    numpy's scalar conversion value by value) and a quarter of np.array's."""
    column = np.empty(count, dtype=dtype)
    struct.pack_into(f"{count}{'q' if dtype is np.int64 else 'd'}", column, 0, *values)
    return column


def advance_pieces(pose: Pose, pieces: np.ndarray, wheel_radius: float, axle_length: float) -> np.ndarray:
    """The pose after each of the pieces (rows of FIELDS values, in time order), from `pose`:
    a row of x, y, theta each."""
    with np.errstate(all="ignore"):  # both sides of each np.where are worked out
        return _advance(pose, pieces, wheel_radius, axle_length)


def _advance(pose: Pose, pieces: np.ndarray, c: float, b: float) -> np.ndarray:
    k = c / b
    dt = pieces[:, 0]
    gains = pieces[:, (4, 8)]
    w_ss = gains * pieces[:, (1, 5)]  # Segment.scaled; a gain of 1.0 leaves every value as it is
    a = gains * pieces[:, (2, 6)]
    tau = pieces[:, (3, 7)]
    phi0 = gains * 0.0
    transient = a != 0.0
    settles = np.where(transient, tau * np.maximum(0.0, np.log(np.abs(a) * tau / SETTLED_RAD)), 0.0)
    # heading at each piece's start: the scalar path's running sum of the pieces' turns
    turns = k * _difference(_angle(dt[:, None], w_ss, a, tau, phi0, transient))
    headings = np.cumsum(np.concatenate(([pose[2]], turns)))
    # the cuts: [0, p], [p, q], [q, dt], p and q the wheels' settling times within the piece
    first, second = settles.min(axis=1), settles.max(axis=1)
    bounds = np.stack((np.zeros_like(dt), np.clip(first, 0.0, dt), np.clip(second, 0.0, dt), dt), axis=1)
    t0, t1 = bounds[:, :-1].ravel(), bounds[:, 1:].ravel()
    keep = np.flatnonzero(t1 > t0)
    piece = keep // 3
    t0, t1 = t0[keep], t1[keep]
    sw, sa, stau, sphi, strans = (v[piece] for v in (w_ss, a, tau, phi0, transient))
    theta0 = headings[piece]
    arc = (settles[piece] <= t0[:, None]).all(axis=1)
    steps = np.empty(len(keep), dtype=complex)  # dx + i dy, each part added on its own
    # arcs (DiffDrive._arc), from the heading where they start
    arcs = np.flatnonzero(arc)
    if len(arcs):
        h, w, tt = t1[arcs] - t0[arcs], sw[arcs], t0[arcs]
        start = theta0[arcs] + k * _difference(_angle(tt[:, None], w, sa[arcs], stau[arcs], sphi[arcs],
                                                      strans[arcs]))
        v, turn = c * (w[:, 0] + w[:, 1]) / 2.0, c * (w[:, 1] - w[:, 0]) / b * h
        u = turn / 2.0
        chord = v * h * np.where(np.abs(u) < 1e-4, 1.0 - u * u / 6.0, np.sin(u) / u)
        heading = start + turn / 2.0
        steps.real[arcs], steps.imag[arcs] = chord * np.cos(heading), chord * np.sin(heading)
    quads = np.flatnonzero(~arc)
    if len(quads):
        steps[quads] = _quadratures(t0[quads], t1[quads], sw[quads], sa[quads], stau[quads], sphi[quads],
                                    strans[quads], theta0[quads], c, b)
    ends = np.searchsorted(piece, np.arange(len(dt)), "right")  # sub-intervals up to each piece's end
    xy = np.cumsum(np.concatenate(([complex(pose[0], pose[1])], steps)))[ends]
    return np.stack((xy.real, xy.imag, headings[1:]), axis=1)


def _difference(angles: np.ndarray) -> np.ndarray:
    """The right wheel's angle less the left's (a column each)."""
    return angles[:, 1] - angles[:, 0]


def _angle(t, w_ss, a, tau, phi0, transient):
    """Segment.angle at t, for segments starting at 0 (the lag's series where it cancels)."""
    x = t / tau
    lag = x + np.expm1(-x)
    small = x < 1e-3
    if small.any():
        lag = np.where(small, x * x * (0.5 - x * (1 / 6 - x * (1 / 24 - x / 120))), lag)
    moving = phi0 + (w_ss + a) * t - a * tau * lag
    return moving if transient.all() else np.where(transient, moving, phi0 + w_ss * t)


def _speed(t, w_ss, a, tau, transient):
    """Segment.speed at t, for segments starting at 0 (t - 0.0 is t: no t is -0.0)."""
    moving = w_ss + a * np.exp(-t / tau)
    return moving if transient.all() else np.where(transient, moving, w_ss + 0.0 * t)


def _quadratures(t0, t1, w_ss, a, tau, phi0, transient, theta0, c, b) -> np.ndarray:
    """DiffDrive._quadrature on each interval (a row of each argument, a column per wheel), as
    dx + i dy."""
    fastest = np.maximum(np.abs(_speed(t0[:, None], w_ss, a, tau, transient)),
                         np.abs(_speed(t1[:, None], w_ss, a, tau, transient))).sum(axis=1)
    limits = np.where(transient, MAX_TRANSIENT_PER_PANEL * tau, np.inf).min(axis=1)
    limits = np.where(fastest > 0.0, np.minimum(limits, MAX_TURN_PER_PANEL * b / (c * fastest)), limits)
    panels = np.maximum(1, np.ceil((t1 - t0) / limits)).astype(np.int64)
    width = (t1 - t0) / panels
    half = 0.5 * width
    # every panel of every interval, then its nodes, a row a panel
    which = np.repeat(np.arange(len(t0)), panels)
    p = np.arange(len(which)) - np.repeat(np.cumsum(panels) - panels, panels)
    mid = t0[which] + (p + 0.5) * width[which]
    t = (mid[:, None] + half[which][:, None] * _NODES).ravel()[:, None]
    node = np.repeat(which, len(_NODES))
    args = (w_ss[node], a[node], tau[node])
    theta = theta0[node] + c / b * _difference(_angle(t, *args, phi0[node], transient[node]))
    speeds = _speed(t, *args, transient[node])
    wv = np.tile(_WEIGHTS, len(which)) * c / 2.0 * (speeds[:, 0] + speeds[:, 1])
    terms = np.empty(len(wv), dtype=complex)
    terms.real, terms.imag = wv * np.cos(theta), wv * np.sin(theta)
    return half * _sums(terms, panels * len(_NODES))


def _sums(terms: np.ndarray, counts: np.ndarray) -> np.ndarray:
    """Each interval's terms (consecutive, `counts` of them) added one after another from 0.0,
    as the scalar loop adds them: a cumsum along the rows of a table of the intervals, padded
    with zeros (which add nothing) to a power of two, one table for each."""
    sums = np.empty(len(counts), dtype=terms.dtype)
    starts = np.cumsum(counts) - counts
    widths = 1 << np.ceil(np.log2(counts)).astype(np.int64)
    for width in np.unique(widths):
        rows = np.flatnonzero(widths == width)
        table = np.zeros((len(rows), width + 1), dtype=terms.dtype)
        n = counts[rows]
        place = np.arange(width) < n[:, None]
        table[:, 1:][place] = terms[(starts[rows][:, None] + np.arange(width))[place]]
        sums[rows] = np.cumsum(table, axis=1)[:, -1]
    return sums
