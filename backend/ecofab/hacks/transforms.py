"""Rigid transforms as 4×4 numpy arrays (millimetres, degrees), with derivatives for kinematic chains.

FabHacks' conventions (seed 4.2; shared/reference/fabhacks.md §3): a frame is a position and XYZ Euler
angles, R = Rz(c)·Ry(b)·Rx(a). Everything is kept as matrices; Euler angles appear only at the edges
(input frames, reports), never inside a chain.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from .tolerances import GIMBAL_LOCK_EPS

__all__ = ["DEG", "Chain", "euler_xyz", "frame", "matrix_to_euler_xyz", "rot_x", "rot_y", "rot_z", "translation"]

DEG = math.pi / 180.0


def translation(x: float, y: float, z: float) -> np.ndarray:
    """The 4×4 homogeneous translation by (x, y, z).

    Parameters
    ----------
    x, y, z : float
        The offset, mm.

    Returns
    -------
    (4, 4) float ndarray
        The transform.
    """
    m = np.eye(4)
    m[:3, 3] = (x, y, z)
    return m


def _rot(axis: int, deg: float) -> np.ndarray:
    c, s = math.cos(deg * DEG), math.sin(deg * DEG)
    m = np.eye(4)
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    m[i, i], m[i, j], m[j, i], m[j, j] = c, -s, s, c
    return m


def _drot(axis: int, deg: float) -> np.ndarray:
    """The derivative d R_axis(deg) / d deg (radian factor included)."""
    c, s = math.cos(deg * DEG), math.sin(deg * DEG)
    m = np.zeros((4, 4))
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    m[i, i], m[i, j], m[j, i], m[j, j] = -s * DEG, -c * DEG, c * DEG, -s * DEG
    return m


def rot_x(deg: float) -> np.ndarray:
    """The 4×4 rotation about x.

    Parameters
    ----------
    deg : float
        The angle, degrees (counter-clockwise looking down the axis).

    Returns
    -------
    (4, 4) float ndarray
        The transform (no translation).
    """
    return _rot(0, deg)


def rot_y(deg: float) -> np.ndarray:
    """The 4×4 rotation about y.

    Parameters
    ----------
    deg : float
        The angle, degrees (counter-clockwise looking down the axis).

    Returns
    -------
    (4, 4) float ndarray
        The transform (no translation).
    """
    return _rot(1, deg)


def rot_z(deg: float) -> np.ndarray:
    """The 4×4 rotation about z.

    Parameters
    ----------
    deg : float
        The angle, degrees (counter-clockwise looking down the axis).

    Returns
    -------
    (4, 4) float ndarray
        The transform (no translation).
    """
    return _rot(2, deg)


def euler_xyz(a: float, b: float, c: float) -> np.ndarray:
    """The rotation R = Rz(c)·Ry(b)·Rx(a) as a 4×4 transform.

    Parameters
    ----------
    a, b, c : float
        The XYZ Euler angles, degrees.

    Returns
    -------
    (4, 4) float ndarray
        The transform (no translation).
    """
    return rot_z(c) @ rot_y(b) @ rot_x(a)


def frame(pos: Sequence[float], rot: Sequence[float]) -> np.ndarray:
    """The 4×4 transform of a FabHaL ``Frame(pos, rot)``.

    Parameters
    ----------
    pos : (3,) float
        The position, mm.
    rot : (3,) float
        XYZ Euler angles, degrees (:func:`euler_xyz`).

    Returns
    -------
    (4, 4) float ndarray
        Translation by ``pos`` after the rotation.
    """
    m = euler_xyz(*rot)
    m[:3, 3] = pos
    return m


def matrix_to_euler_xyz(m: np.ndarray) -> tuple[float, float, float]:
    """XYZ Euler angles of a rotation, the inverse of :func:`euler_xyz`.

    Parameters
    ----------
    m : (4, 4) or (3, 3) float ndarray
        A rigid transform or its rotation.

    Returns
    -------
    tuple of 3 float
        (a, b, c) degrees, b in [-90, 90]; in gimbal lock (|b| = 90) a is taken as 0 and the turn put in c.
    """
    r = m[:3, :3]
    b = math.degrees(math.asin(max(-1.0, min(1.0, -r[2, 0]))))
    if abs(r[2, 0]) < 1 - GIMBAL_LOCK_EPS:
        a = math.degrees(math.atan2(r[2, 1], r[2, 2]))
        c = math.degrees(math.atan2(r[1, 0], r[0, 0]))
    else:  # gimbal lock: put everything in c
        a = 0.0
        c = math.degrees(math.atan2(-r[0, 1], r[1, 1]))
    return a, b, c


class Chain:
    """A product of 4×4 factors and its derivatives with respect to ``n`` parameters (product rule).

    ``mul(M, dM)`` appends a factor; ``dM`` maps parameter index → dM/dq_index (factors that do not depend
    on a parameter leave it out).
    """

    def __init__(self, n: int) -> None:
        self.m = np.eye(4)
        self.d = np.zeros((n, 4, 4))

    def mul(self, factor: np.ndarray, dfactor: dict[int, np.ndarray] | None = None) -> Chain:
        new_d = self.d @ factor
        for k, dm in (dfactor or {}).items():
            new_d[k] += self.m @ dm
        self.d = new_d
        self.m = self.m @ factor
        return self

    def rot(self, axis: int, deg: float, grads: dict[int, float] | None = None) -> Chain:
        """Append R_axis(deg) where deg depends linearly on parameters: d deg / d q_k = grads[k]."""
        d = _drot(axis, deg)
        return self.mul(_rot(axis, deg), {k: d * g for k, g in (grads or {}).items()})

    def trans(self, p: Sequence[float], grads: dict[int, Sequence[float]] | None = None) -> Chain:
        """Append T(p) where d p / d q_k = grads[k] (3-vectors)."""
        dfac = {}
        for k, g in (grads or {}).items():
            dm = np.zeros((4, 4))
            dm[:3, 3] = g
            dfac[k] = dm
        return self.mul(translation(*p), dfac)
