"""tf_transformations: tf's transformations API (quaternions [x, y, z, w], Euler angles in any of the 24
axis conventions, 4x4 homogeneous matrices), on numpy, written from the rotation math.

An Euler convention is 's' (static axes) or 'r' (rotating axes) and three axes: 'sxyz' (the default) turns
about x by ai, then about the fixed y by aj, then the fixed z by ak, so its matrix is Rz(ak) Ry(aj) Rx(ai);
'rxyz' turns about x, then the new y, then the new z: Rx(ai) Ry(aj) Rz(ak). A static convention is the
rotating one of its axes reversed, with its angles reversed. Angles back from a matrix are unique but in
gimbal lock, where the first angle of the rotating sequence is 0, as tf's are. Quaternions from angles are
the product of the three turns' quaternions (w = 1 at zero angles); from a matrix, w >= 0.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

ArrayLike = Any  # a sequence of numbers or a numpy array, as tf takes
_EPS = np.finfo(float).eps * 4.0
_AXIS = {"x": 0, "y": 1, "z": 2}
# the 24 conventions by their tf names
AXES = tuple(f"{frame}{a}{b}{c}" for frame in "sr" for a in "xyz" for b in "xyz" for c in "xyz"
             if a != b and b != c)


def _sequence(axes: str) -> tuple[str, bool]:
    """The convention as its three rotating-frame axes (in order) and whether the angles come reversed."""
    if not isinstance(axes, str) or axes not in AXES:
        raise ValueError(f"axes {axes!r} is not an Euler convention; use 'sxyz' (the default), 'rzyz' or another "
                         "of s|r followed by three axes, no two neighbours alike")
    if axes[0] == "r":
        return axes[1:], False
    return axes[:0:-1], True  # static ABC = rotating CBA, its angles reversed


def _turn(axis: int, angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    m = np.identity(3)
    a, b = [n for n in range(3) if n != axis]
    sign = 1.0 if (axis, a, b) in ((0, 1, 2), (1, 2, 0), (2, 0, 1)) else -1.0
    m[a, a], m[a, b], m[b, a], m[b, b] = c, -s * sign, s * sign, c
    return m


def euler_matrix(ai: float, aj: float, ak: float, axes: str = "sxyz") -> np.ndarray:
    """The 4x4 homogeneous rotation of the three turns."""
    seq, reverse = _sequence(axes)
    angles = (ak, aj, ai) if reverse else (ai, aj, ak)
    m = np.identity(4)
    m[:3, :3] = _turn(_AXIS[seq[0]], angles[0]) @ _turn(_AXIS[seq[1]], angles[1]) @ _turn(_AXIS[seq[2]], angles[2])
    return m


def euler_from_matrix(matrix: Any, axes: str = "sxyz") -> tuple[float, float, float]:
    """(ai, aj, ak) of a rotation matrix (3x3, or the rotation of a 4x4) in the convention."""
    seq, reverse = _sequence(axes)
    r = np.asarray(matrix, dtype=np.float64)[:3, :3]
    i, j, k = (_AXIS[a] for a in seq)
    if i != k:  # Tait-Bryan: R = Ri(a) Rj(b) Rk(c); sign: +1 when i, j, k run cyclically
        s = 1.0 if (i, j, k) in ((0, 1, 2), (1, 2, 0), (2, 0, 1)) else -1.0
        cb = math.hypot(r[i, i], r[i, j])
        b = math.atan2(s * r[i, k], cb)
        if cb > _EPS:
            a = math.atan2(-s * r[j, k], r[k, k])
            c = math.atan2(-s * r[i, j], r[i, i])
        else:  # gimbal lock: the first turn is 0, the last takes it all
            a = 0.0
            c = math.atan2(s * r[j, i], r[j, j])
    else:  # proper Euler: R = Ri(a) Rj(b) Ri(c), m the third axis
        m = 3 - i - j
        s = 1.0 if (i, j, m) in ((0, 1, 2), (1, 2, 0), (2, 0, 1)) else -1.0
        sb = math.hypot(r[j, i], r[m, i])
        b = math.atan2(sb, r[i, i])
        if sb > _EPS:
            a = math.atan2(r[j, i], -s * r[m, i])
            c = math.atan2(r[i, j], s * r[i, m])
        else:
            a = 0.0
            c = math.atan2(-s * r[j, m], r[j, j])
    return (c, b, a) if reverse else (a, b, c)


def _quaternion_about(axis: int, angle: float) -> np.ndarray:
    q = np.zeros(4)
    q[axis] = math.sin(angle / 2)
    q[3] = math.cos(angle / 2)
    return q


def quaternion_from_euler(ai: float, aj: float, ak: float,
                          axes: str = "sxyz") -> np.ndarray:
    """[x, y, z, w] of the three turns."""
    seq, reverse = _sequence(axes)
    angles = (ak, aj, ai) if reverse else (ai, aj, ak)
    q = _quaternion_about(_AXIS[seq[0]], angles[0])
    q = quaternion_multiply(q, _quaternion_about(_AXIS[seq[1]], angles[1]))
    return quaternion_multiply(q, _quaternion_about(_AXIS[seq[2]], angles[2]))


def euler_from_quaternion(quaternion: ArrayLike, axes: str = "sxyz"
                          ) -> tuple[float, float, float]:
    return euler_from_matrix(quaternion_matrix(quaternion), axes)


def quaternion_multiply(quaternion1: ArrayLike, quaternion0: ArrayLike) -> np.ndarray:
    """quaternion1 * quaternion0: quaternion0's turn first, then quaternion1's."""
    x1, y1, z1, w1 = (float(v) for v in quaternion1)
    x0, y0, z0, w0 = (float(v) for v in quaternion0)
    return np.array([w1 * x0 + x1 * w0 + y1 * z0 - z1 * y0,
                     w1 * y0 - x1 * z0 + y1 * w0 + z1 * x0,
                     w1 * z0 + x1 * y0 - y1 * x0 + z1 * w0,
                     w1 * w0 - x1 * x0 - y1 * y0 - z1 * z0])


def quaternion_conjugate(quaternion: ArrayLike) -> np.ndarray:
    x, y, z, w = (float(v) for v in quaternion)
    return np.array([-x, -y, -z, w])


def quaternion_inverse(quaternion: ArrayLike) -> np.ndarray:
    q = np.asarray(quaternion, dtype=np.float64)
    norm2 = float(np.dot(q, q))
    if norm2 == 0.0:
        raise ValueError("a zero quaternion has no inverse")
    return quaternion_conjugate(q) / norm2


def quaternion_matrix(quaternion: ArrayLike) -> np.ndarray:
    """The 4x4 homogeneous rotation of a quaternion [x, y, z, w] (normalized first)."""
    q = np.array(quaternion, dtype=np.float64)[:4]
    n = float(np.dot(q, q))
    if n < _EPS:
        return np.identity(4)
    x, y, z, w = q * math.sqrt(2.0 / n)
    return np.array([[1.0 - y * y - z * z, x * y - z * w, x * z + y * w, 0.0],
                     [x * y + z * w, 1.0 - x * x - z * z, y * z - x * w, 0.0],
                     [x * z - y * w, y * z + x * w, 1.0 - x * x - y * y, 0.0],
                     [0.0, 0.0, 0.0, 1.0]])


def quaternion_from_matrix(matrix: Any) -> np.ndarray:
    """[x, y, z, w] of a rotation matrix (its rotation part), with w >= 0."""
    r = np.asarray(matrix, dtype=np.float64)[:3, :3]
    # the largest of 4w², 4x², 4y², 4z² gives the best-conditioned formulas
    t = np.array([1.0 + r[0, 0] - r[1, 1] - r[2, 2], 1.0 - r[0, 0] + r[1, 1] - r[2, 2],
                  1.0 - r[0, 0] - r[1, 1] + r[2, 2], 1.0 + r[0, 0] + r[1, 1] + r[2, 2]])
    best = int(np.argmax(t))
    s = 0.5 / math.sqrt(t[best])
    if best == 3:
        q = [(r[2, 1] - r[1, 2]) * s, (r[0, 2] - r[2, 0]) * s, (r[1, 0] - r[0, 1]) * s, 0.25 / s]
    elif best == 0:
        q = [0.25 / s, (r[0, 1] + r[1, 0]) * s, (r[0, 2] + r[2, 0]) * s, (r[2, 1] - r[1, 2]) * s]
    elif best == 1:
        q = [(r[0, 1] + r[1, 0]) * s, 0.25 / s, (r[1, 2] + r[2, 1]) * s, (r[0, 2] - r[2, 0]) * s]
    else:
        q = [(r[0, 2] + r[2, 0]) * s, (r[1, 2] + r[2, 1]) * s, 0.25 / s, (r[1, 0] - r[0, 1]) * s]
    out = np.array(q)
    return -out if out[3] < 0 else out


def quaternion_about_axis(angle: float, axis: ArrayLike) -> np.ndarray:
    v = unit_vector(axis) * math.sin(angle / 2.0)
    return np.array([v[0], v[1], v[2], math.cos(angle / 2.0)])


def quaternion_slerp(quat0: ArrayLike, quat1: ArrayLike, fraction: float, spin: int = 0,
                     shortestpath: bool = True) -> np.ndarray:
    """The rotation `fraction` of the way from quat0 to quat1 (the short way round unless told)."""
    q0, q1 = unit_vector(quat0[:4]), unit_vector(quat1[:4])
    if fraction == 0.0:
        return q0
    if fraction == 1.0:
        return q1
    d = float(np.dot(q0, q1))
    if abs(abs(d) - 1.0) < _EPS:
        return q0
    if shortestpath and d < 0.0:
        d, q1 = -d, -q1
    angle = math.acos(max(-1.0, min(1.0, d))) + spin * math.pi
    if abs(angle) < _EPS:
        return q0
    isin = 1.0 / math.sin(angle)
    return np.asarray(q0 * (math.sin((1.0 - fraction) * angle) * isin) + q1 * (math.sin(fraction * angle) * isin))


def random_quaternion(rand: ArrayLike | None = None) -> np.ndarray:
    """A uniformly random rotation from three numbers in [0, 1) (`rand`); without them, from `random`, which
    a launch seeds."""
    import random

    r = list(rand) if rand is not None else [random.random() for _ in range(3)]
    r1, r2 = math.sqrt(1.0 - r[0]), math.sqrt(r[0])
    t1, t2 = 2 * math.pi * r[1], 2 * math.pi * r[2]
    return np.array([math.sin(t1) * r1, math.cos(t1) * r1, math.sin(t2) * r2, math.cos(t2) * r2])


def identity_matrix() -> np.ndarray:
    return np.identity(4)


def translation_matrix(direction: ArrayLike) -> np.ndarray:
    m = np.identity(4)
    m[:3, 3] = np.asarray(direction, dtype=np.float64)[:3]
    return m


def translation_from_matrix(matrix: Any) -> np.ndarray:
    return np.array(matrix, dtype=np.float64, copy=True)[:3, 3]


def rotation_matrix(angle: float, direction: ArrayLike, point: ArrayLike | None = None) -> np.ndarray:
    """The 4x4 turn by `angle` about the axis `direction` through `point` (the origin if None)."""
    m = np.identity(4)
    m[:3, :3] = quaternion_matrix(quaternion_about_axis(angle, direction))[:3, :3]
    if point is not None:
        p = np.asarray(point, dtype=np.float64)[:3]
        m[:3, 3] = p - m[:3, :3] @ p
    return m


def concatenate_matrices(*matrices: Any) -> np.ndarray:
    m = np.identity(4)
    for other in matrices:
        m = m @ np.asarray(other, dtype=np.float64)
    return m


def inverse_matrix(matrix: Any) -> np.ndarray:
    return np.linalg.inv(np.asarray(matrix, dtype=np.float64))


def is_same_transform(matrix0: Any, matrix1: Any) -> bool:
    m0 = np.array(matrix0, dtype=np.float64, copy=True)
    m1 = np.array(matrix1, dtype=np.float64, copy=True)
    return bool(np.allclose(m0 / m0[3, 3], m1 / m1[3, 3]))


def vector_norm(data: Any, axis: int | None = None) -> Any:
    a = np.asarray(data, dtype=np.float64)
    if axis is None:
        return float(math.sqrt(float(np.dot(a.ravel(), a.ravel()))))
    return np.sqrt(np.sum(a * a, axis=axis))


def unit_vector(data: Any, axis: int | None = None) -> np.ndarray:
    a = np.array(data, dtype=np.float64, copy=True)
    if axis is None:
        return a / math.sqrt(float(np.dot(a.ravel(), a.ravel())))
    return np.asarray(a / np.expand_dims(np.sqrt(np.sum(a * a, axis=axis)), axis))


__all__ = ["AXES", "concatenate_matrices", "euler_from_matrix", "euler_from_quaternion", "euler_matrix",
           "identity_matrix", "inverse_matrix", "is_same_transform", "quaternion_about_axis",
           "quaternion_conjugate", "quaternion_from_euler", "quaternion_from_matrix", "quaternion_inverse",
           "quaternion_matrix", "quaternion_multiply", "quaternion_slerp", "random_quaternion", "rotation_matrix",
           "translation_from_matrix", "translation_matrix", "unit_vector", "vector_norm"]
