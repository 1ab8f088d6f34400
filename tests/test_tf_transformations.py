"""tf_transformations: Euler angles in the 24 conventions, quaternions [x, y, z, w], homogeneous matrices."""

from __future__ import annotations

import io
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from graphsim.compat import tf_transformations as tft

angles = st.floats(min_value=-math.pi, max_value=math.pi, allow_nan=False)


@settings(max_examples=300, deadline=None)
@given(st.sampled_from(tft.AXES), angles, angles, angles)
def test_angles_matrices_and_quaternions_agree_in_every_convention(axes, ai, aj, ak):
    m = tft.euler_matrix(ai, aj, ak, axes)
    assert np.allclose(m[:3, :3] @ m[:3, :3].T, np.identity(3)) and np.isclose(np.linalg.det(m[:3, :3]), 1.0)
    back = tft.euler_from_matrix(m, axes)
    assert np.allclose(tft.euler_matrix(*back, axes), m, atol=1e-9)  # the same rotation, whichever angles
    q = tft.quaternion_from_euler(ai, aj, ak, axes)
    assert np.isclose(np.linalg.norm(q), 1.0) and np.allclose(tft.quaternion_matrix(q), m, atol=1e-9)
    assert np.allclose(tft.euler_matrix(*tft.euler_from_quaternion(q, axes), axes), m, atol=1e-9)
    from_matrix = tft.quaternion_from_matrix(m)
    assert from_matrix[3] >= 0 and np.allclose(tft.quaternion_matrix(from_matrix), m, atol=1e-9)


def test_the_values_tf_documents():
    assert np.allclose(tft.quaternion_from_euler(1, 2, 3, "ryxz"), [0.310622, -0.718287, 0.444435, 0.435953])
    assert np.isclose(np.sum(tft.euler_matrix(1, 2, 3, "syxz")[0]), -1.34786452)
    assert np.allclose(tft.euler_from_quaternion([0.06146124, 0, 0, 0.99810947]), [0.123, 0, 0])
    assert np.allclose(tft.quaternion_multiply([1, -2, 3, 4], [-5, 6, 7, 8]), [-44, -14, 48, 28])
    assert np.allclose(tft.quaternion_about_axis(0.123, (1, 0, 0)), [0.06146124, 0, 0, 0.99810947])
    assert np.allclose(tft.quaternion_from_matrix(np.diag([1, -1, -1, 1])), [1, 0, 0, 0])
    assert np.allclose(tft.quaternion_matrix([0.06146124, 0, 0, 0.99810947]), tft.rotation_matrix(0.123, (1, 0, 0)))
    # yaw from a planar robot's orientation, the most common use
    q = tft.quaternion_from_euler(0.0, 0.0, 1.2)
    assert np.allclose(q, [0, 0, math.sin(0.6), math.cos(0.6)]) and np.isclose(tft.euler_from_quaternion(q)[2], 1.2)


def test_in_gimbal_lock_the_first_turn_of_the_rotating_sequence_is_zero():
    # static sxyz is rotating zyx: its last angle (about z) is the one set to 0, as tf sets it
    ai, aj, ak = tft.euler_from_matrix(tft.euler_matrix(0.3, math.pi / 2, 0.7, "sxyz"), "sxyz")
    assert ak == 0.0 and np.isclose(aj, math.pi / 2) and np.isclose(ai, 0.3 - 0.7)
    ai, aj, ak = tft.euler_from_matrix(tft.euler_matrix(0.3, 0.0, 0.7, "rzyz"), "rzyz")
    assert ai == 0.0 and aj == 0.0 and np.isclose(ak, 1.0)


def test_matrices_compose_invert_and_carry_translations():
    t = tft.translation_matrix([1.0, 2.0, 3.0])
    r = tft.rotation_matrix(math.pi / 2, [0, 0, 1], point=[1, 0, 0])
    m = tft.concatenate_matrices(t, r)
    assert np.allclose(tft.translation_from_matrix(t), [1, 2, 3])
    assert np.allclose(m @ [1, 0, 0, 1], [2, 2, 3, 1])  # the point on the axis stays, then moves by t
    assert tft.is_same_transform(tft.inverse_matrix(m) @ m, tft.identity_matrix())
    q0, q1 = tft.quaternion_from_euler(0, 0, 0.2), tft.quaternion_from_euler(0, 0, 1.0)
    assert np.allclose(tft.quaternion_slerp(q0, q1, 0.5), tft.quaternion_from_euler(0, 0, 0.6))
    assert np.allclose(tft.quaternion_multiply(q1, tft.quaternion_inverse(q1)), [0, 0, 0, 1])
    assert np.isclose(tft.vector_norm(tft.random_quaternion([0.1, 0.2, 0.3])), 1.0)


def test_a_bad_convention_says_which_ones_there_are():
    with pytest.raises(ValueError, match="axes 'sxxz' is not an Euler convention; use 'sxyz'"):
        tft.euler_matrix(0, 0, 0, "sxxz")
    with pytest.raises(ValueError, match="a zero quaternion has no inverse"):
        tft.quaternion_inverse([0, 0, 0, 0])


def test_a_launched_program_imports_it_as_tf_transformations(tmp_path):
    from graphsim.compat.launcher import launch

    path = tmp_path / "yaw.py"
    path.write_text("from tf_transformations import euler_from_quaternion, quaternion_from_euler\n"
                    "print(round(euler_from_quaternion(quaternion_from_euler(0, 0, 0.5))[2], 6))\n")
    out = io.StringIO()
    assert launch([str(path)], until=1.0, stdout=out).exit_code == 0
    assert "0.5\n" in out.getvalue()
