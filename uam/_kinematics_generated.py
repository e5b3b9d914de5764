"""Kinematics kernels generated from the sympy model of :mod:`uam.kinematics`.

Do not edit. Regenerate with
``python -c 'import uam.kinematics as k; k._write_generated_module()'``;
``tests/uam/test_kinematics.py`` checks that this file is the generator's output.
"""

import math

import numba
import numpy


def fkine_paper_np(q, l1, l2, l3, lc, out):
    _q0 = q[..., 0]
    _q1 = q[..., 1]
    _q2 = q[..., 2]
    _q3 = q[..., 3]
    _q4 = q[..., 4]
    _q5 = q[..., 5]
    _q6 = q[..., 6]
    _c0 = _q3 + _q4
    _c1 = _q5 + _q6
    _c2 = l2*numpy.cos(_q5) + l3*numpy.cos(_c1)
    out[..., 0] = _c2*numpy.cos(_c0) + _q0
    out[..., 1] = _c2*numpy.sin(_c0) + _q1
    out[..., 2] = _q2 - l1*numpy.sin(_q4) - l2*numpy.sin(_q5) + l3*numpy.sin(_c1) + lc
    return out


def jacobian_paper_np(q, l1, l2, l3, lc, out):
    _q0 = q[..., 0]
    _q1 = q[..., 1]
    _q2 = q[..., 2]
    _q3 = q[..., 3]
    _q4 = q[..., 4]
    _q5 = q[..., 5]
    _q6 = q[..., 6]
    _c0 = numpy.cos(_q3)
    _c1 = numpy.sin(_q3)
    _c2 = _q3 + _q4
    _c3 = numpy.sin(_c2)
    _c4 = l2*numpy.cos(_q5)
    _c5 = _q5 + _q6
    _c6 = numpy.cos(_c5)
    _c7 = _c6*l3
    _c8 = _c4 + _c7
    _c9 = -_c3*_c8
    _c10 = numpy.cos(_c2)
    _c11 = l3*numpy.sin(_c5)
    _c12 = -_c11 - l2*numpy.sin(_q5)
    _c13 = _c10*_c8
    out[..., 0, 0] = _c0
    out[..., 0, 1] = -_c1
    out[..., 0, 2] = 0
    out[..., 0, 3] = _c9
    out[..., 0, 4] = _c9
    out[..., 0, 5] = _c10*_c12
    out[..., 0, 6] = -_c10*_c11
    out[..., 1, 0] = _c1
    out[..., 1, 1] = _c0
    out[..., 1, 2] = 0
    out[..., 1, 3] = _c13
    out[..., 1, 4] = _c13
    out[..., 1, 5] = _c12*_c3
    out[..., 1, 6] = -_c11*_c3
    out[..., 2, 0] = 0
    out[..., 2, 1] = 0
    out[..., 2, 2] = 1
    out[..., 2, 3] = 0
    out[..., 2, 4] = -l1*numpy.cos(_q4)
    out[..., 2, 5] = -_c4 + _c6*l3
    out[..., 2, 6] = _c7
    return out


@numba.njit(cache=True)
def fkine_paper_nb(q, l1, l2, l3, lc, out):
    _q0 = q[0]
    _q1 = q[1]
    _q2 = q[2]
    _q3 = q[3]
    _q4 = q[4]
    _q5 = q[5]
    _q6 = q[6]
    _c0 = _q3 + _q4
    _c1 = _q5 + _q6
    _c2 = l2*math.cos(_q5) + l3*math.cos(_c1)
    out[0] = _c2*math.cos(_c0) + _q0
    out[1] = _c2*math.sin(_c0) + _q1
    out[2] = _q2 - l1*math.sin(_q4) - l2*math.sin(_q5) + l3*math.sin(_c1) + lc
    return out


@numba.njit(cache=True)
def jacobian_paper_nb(q, l1, l2, l3, lc, out):
    _q0 = q[0]
    _q1 = q[1]
    _q2 = q[2]
    _q3 = q[3]
    _q4 = q[4]
    _q5 = q[5]
    _q6 = q[6]
    _c0 = math.cos(_q3)
    _c1 = math.sin(_q3)
    _c2 = _q3 + _q4
    _c3 = math.sin(_c2)
    _c4 = l2*math.cos(_q5)
    _c5 = _q5 + _q6
    _c6 = math.cos(_c5)
    _c7 = _c6*l3
    _c8 = _c4 + _c7
    _c9 = -_c3*_c8
    _c10 = math.cos(_c2)
    _c11 = l3*math.sin(_c5)
    _c12 = -_c11 - l2*math.sin(_q5)
    _c13 = _c10*_c8
    out[0, 0] = _c0
    out[0, 1] = -_c1
    out[0, 2] = 0
    out[0, 3] = _c9
    out[0, 4] = _c9
    out[0, 5] = _c10*_c12
    out[0, 6] = -_c10*_c11
    out[1, 0] = _c1
    out[1, 1] = _c0
    out[1, 2] = 0
    out[1, 3] = _c13
    out[1, 4] = _c13
    out[1, 5] = _c12*_c3
    out[1, 6] = -_c11*_c3
    out[2, 0] = 0
    out[2, 1] = 0
    out[2, 2] = 1
    out[2, 3] = 0
    out[2, 4] = -l1*math.cos(_q4)
    out[2, 5] = -_c4 + _c6*l3
    out[2, 6] = _c7
    return out


@numba.njit(cache=True)
def fkine_jacobian_paper_nb(q, l1, l2, l3, lc, h, J):
    _q0 = q[0]
    _q1 = q[1]
    _q2 = q[2]
    _q3 = q[3]
    _q4 = q[4]
    _q5 = q[5]
    _q6 = q[6]
    _f0 = _q3 + _q4
    _f1 = _q5 + _q6
    _f2 = l2*math.cos(_q5) + l3*math.cos(_f1)
    h[0] = _f2*math.cos(_f0) + _q0
    h[1] = _f2*math.sin(_f0) + _q1
    h[2] = _q2 - l1*math.sin(_q4) - l2*math.sin(_q5) + l3*math.sin(_f1) + lc
    _c0 = math.cos(_q3)
    _c1 = math.sin(_q3)
    _c2 = _q3 + _q4
    _c3 = math.sin(_c2)
    _c4 = l2*math.cos(_q5)
    _c5 = _q5 + _q6
    _c6 = math.cos(_c5)
    _c7 = _c6*l3
    _c8 = _c4 + _c7
    _c9 = -_c3*_c8
    _c10 = math.cos(_c2)
    _c11 = l3*math.sin(_c5)
    _c12 = -_c11 - l2*math.sin(_q5)
    _c13 = _c10*_c8
    J[0, 0] = _c0
    J[0, 1] = -_c1
    J[0, 2] = 0
    J[0, 3] = _c9
    J[0, 4] = _c9
    J[0, 5] = _c10*_c12
    J[0, 6] = -_c10*_c11
    J[1, 0] = _c1
    J[1, 1] = _c0
    J[1, 2] = 0
    J[1, 3] = _c13
    J[1, 4] = _c13
    J[1, 5] = _c12*_c3
    J[1, 6] = -_c11*_c3
    J[2, 0] = 0
    J[2, 1] = 0
    J[2, 2] = 1
    J[2, 3] = 0
    J[2, 4] = -l1*math.cos(_q4)
    J[2, 5] = -_c4 + _c6*l3
    J[2, 6] = _c7


def fkine_geometric_np(q, l1, l2, l3, lc, out):
    _q0 = q[..., 0]
    _q1 = q[..., 1]
    _q2 = q[..., 2]
    _q3 = q[..., 3]
    _q4 = q[..., 4]
    _q5 = q[..., 5]
    _q6 = q[..., 6]
    _c0 = _q3 + _q4
    _c1 = _q5 + _q6
    _c2 = l2*numpy.cos(_q5) + l3*numpy.cos(_c1)
    out[..., 0] = _c2*numpy.cos(_c0) + _q0
    out[..., 1] = _c2*numpy.sin(_c0) + _q1
    out[..., 2] = _q2 - l1 - l2*numpy.sin(_q5) - l3*numpy.sin(_c1) + lc
    return out


def jacobian_geometric_np(q, l1, l2, l3, lc, out):
    _q0 = q[..., 0]
    _q1 = q[..., 1]
    _q2 = q[..., 2]
    _q3 = q[..., 3]
    _q4 = q[..., 4]
    _q5 = q[..., 5]
    _q6 = q[..., 6]
    _c0 = numpy.cos(_q3)
    _c1 = numpy.sin(_q3)
    _c2 = _q3 + _q4
    _c3 = numpy.sin(_c2)
    _c4 = _q5 + _q6
    _c5 = l3*numpy.cos(_c4)
    _c6 = _c5 + l2*numpy.cos(_q5)
    _c7 = -_c3*_c6
    _c8 = numpy.cos(_c2)
    _c9 = l3*numpy.sin(_c4)
    _c10 = -_c9 - l2*numpy.sin(_q5)
    _c11 = _c6*_c8
    out[..., 0, 0] = _c0
    out[..., 0, 1] = -_c1
    out[..., 0, 2] = 0
    out[..., 0, 3] = _c7
    out[..., 0, 4] = _c7
    out[..., 0, 5] = _c10*_c8
    out[..., 0, 6] = -_c8*_c9
    out[..., 1, 0] = _c1
    out[..., 1, 1] = _c0
    out[..., 1, 2] = 0
    out[..., 1, 3] = _c11
    out[..., 1, 4] = _c11
    out[..., 1, 5] = _c10*_c3
    out[..., 1, 6] = -_c3*_c9
    out[..., 2, 0] = 0
    out[..., 2, 1] = 0
    out[..., 2, 2] = 1
    out[..., 2, 3] = 0
    out[..., 2, 4] = 0
    out[..., 2, 5] = -_c6
    out[..., 2, 6] = -_c5
    return out


@numba.njit(cache=True)
def fkine_geometric_nb(q, l1, l2, l3, lc, out):
    _q0 = q[0]
    _q1 = q[1]
    _q2 = q[2]
    _q3 = q[3]
    _q4 = q[4]
    _q5 = q[5]
    _q6 = q[6]
    _c0 = _q3 + _q4
    _c1 = _q5 + _q6
    _c2 = l2*math.cos(_q5) + l3*math.cos(_c1)
    out[0] = _c2*math.cos(_c0) + _q0
    out[1] = _c2*math.sin(_c0) + _q1
    out[2] = _q2 - l1 - l2*math.sin(_q5) - l3*math.sin(_c1) + lc
    return out


@numba.njit(cache=True)
def jacobian_geometric_nb(q, l1, l2, l3, lc, out):
    _q0 = q[0]
    _q1 = q[1]
    _q2 = q[2]
    _q3 = q[3]
    _q4 = q[4]
    _q5 = q[5]
    _q6 = q[6]
    _c0 = math.cos(_q3)
    _c1 = math.sin(_q3)
    _c2 = _q3 + _q4
    _c3 = math.sin(_c2)
    _c4 = _q5 + _q6
    _c5 = l3*math.cos(_c4)
    _c6 = _c5 + l2*math.cos(_q5)
    _c7 = -_c3*_c6
    _c8 = math.cos(_c2)
    _c9 = l3*math.sin(_c4)
    _c10 = -_c9 - l2*math.sin(_q5)
    _c11 = _c6*_c8
    out[0, 0] = _c0
    out[0, 1] = -_c1
    out[0, 2] = 0
    out[0, 3] = _c7
    out[0, 4] = _c7
    out[0, 5] = _c10*_c8
    out[0, 6] = -_c8*_c9
    out[1, 0] = _c1
    out[1, 1] = _c0
    out[1, 2] = 0
    out[1, 3] = _c11
    out[1, 4] = _c11
    out[1, 5] = _c10*_c3
    out[1, 6] = -_c3*_c9
    out[2, 0] = 0
    out[2, 1] = 0
    out[2, 2] = 1
    out[2, 3] = 0
    out[2, 4] = 0
    out[2, 5] = -_c6
    out[2, 6] = -_c5
    return out


@numba.njit(cache=True)
def fkine_jacobian_geometric_nb(q, l1, l2, l3, lc, h, J):
    _q0 = q[0]
    _q1 = q[1]
    _q2 = q[2]
    _q3 = q[3]
    _q4 = q[4]
    _q5 = q[5]
    _q6 = q[6]
    _f0 = _q3 + _q4
    _f1 = _q5 + _q6
    _f2 = l2*math.cos(_q5) + l3*math.cos(_f1)
    h[0] = _f2*math.cos(_f0) + _q0
    h[1] = _f2*math.sin(_f0) + _q1
    h[2] = _q2 - l1 - l2*math.sin(_q5) - l3*math.sin(_f1) + lc
    _c0 = math.cos(_q3)
    _c1 = math.sin(_q3)
    _c2 = _q3 + _q4
    _c3 = math.sin(_c2)
    _c4 = _q5 + _q6
    _c5 = l3*math.cos(_c4)
    _c6 = _c5 + l2*math.cos(_q5)
    _c7 = -_c3*_c6
    _c8 = math.cos(_c2)
    _c9 = l3*math.sin(_c4)
    _c10 = -_c9 - l2*math.sin(_q5)
    _c11 = _c6*_c8
    J[0, 0] = _c0
    J[0, 1] = -_c1
    J[0, 2] = 0
    J[0, 3] = _c7
    J[0, 4] = _c7
    J[0, 5] = _c10*_c8
    J[0, 6] = -_c8*_c9
    J[1, 0] = _c1
    J[1, 1] = _c0
    J[1, 2] = 0
    J[1, 3] = _c11
    J[1, 4] = _c11
    J[1, 5] = _c10*_c3
    J[1, 6] = -_c3*_c9
    J[2, 0] = 0
    J[2, 1] = 0
    J[2, 2] = 1
    J[2, 3] = 0
    J[2, 4] = 0
    J[2, 5] = -_c6
    J[2, 6] = -_c5


@numba.njit(cache=True)
def fkine_nb(conv, q, L, out):
    """``fkine`` of convention ``CONVENTIONS[conv]`` with lengths ``L``."""
    if conv == 0:
        fkine_paper_nb(q, L[0], L[1], L[2], L[3], out)
    else:
        fkine_geometric_nb(q, L[0], L[1], L[2], L[3], out)


@numba.njit(cache=True)
def jacobian_nb(conv, q, L, out):
    """``jacobian`` of convention ``CONVENTIONS[conv]`` with lengths ``L``."""
    if conv == 0:
        jacobian_paper_nb(q, L[0], L[1], L[2], L[3], out)
    else:
        jacobian_geometric_nb(q, L[0], L[1], L[2], L[3], out)


@numba.njit(cache=True)
def fkine_jacobian_nb(conv, q, L, h, J):
    """``fkine`` into `h` and ``jacobian`` into `J` of ``CONVENTIONS[conv]``."""
    if conv == 0:
        fkine_jacobian_paper_nb(q, L[0], L[1], L[2], L[3], h, J)
    else:
        fkine_jacobian_geometric_nb(q, L[0], L[1], L[2], L[3], h, J)
