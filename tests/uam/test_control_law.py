"""The law's structures: system matrices, one member's law, a linear channel at a stage."""

import numpy as np

from uam.control_law import Channel, Channels, Law, member_law, system_matrices
from uam.realisations import lti


def _filters(rng, n, count):
    return [lti.Filter(rng.normal(size=(n, n)), rng.normal(size=n), rng.normal(size=n),
                       float(rng.normal())) for _ in range(count)]


def test_system_matrices_hold_each_members_filter():
    rng = np.random.default_rng(0)
    filters = _filters(rng, 3, 4)
    S = system_matrices(filters)
    assert S.shape == (4, 4, 4)
    for b, f in enumerate(filters):
        np.testing.assert_array_equal(S[b, :3, :3], f.A)
        np.testing.assert_array_equal(S[b, :3, 3], f.B)
        np.testing.assert_array_equal(S[b, 3, :3], f.C)
        assert S[b, 3, 3] == f.D
    static = system_matrices([lti.IDENTITY, lti.ZERO])
    np.testing.assert_array_equal(static, [[[1.0]], [[0.0]]])


def test_linear_channel_stage_is_C_x_plus_D_e_and_A_x_plus_B_e():
    # the compiled stage against the state-space formulas written here, per axis
    rng = np.random.default_rng(1)
    f = _filters(rng, 4, 1)[0]
    S = system_matrices([f])[0]
    base = 7
    y = rng.normal(size=base + 3 * 4 + 5)
    e = tuple(rng.normal(size=3))
    dy = np.zeros_like(y)
    out = lti.stage(S, e, y, base, dy)
    for i in range(3):
        x = y[base + 4 * i: base + 4 * (i + 1)]
        assert abs(out[i] - (f.C @ x + f.D * e[i])) <= 1e-14 * (1 + abs(out[i]))
        np.testing.assert_allclose(dy[base + 4 * i: base + 4 * (i + 1)], f.A @ x + f.B * e[i],
                                   rtol=1e-14, atol=1e-14)
    assert not dy[:base].any() and not dy[base + 12:].any()
    np.testing.assert_allclose(lti.output(S, e, y, base), out, rtol=1e-15, atol=1e-15)


def test_member_law_takes_one_members_values():
    rng = np.random.default_rng(2)
    B = 3
    law = Law(rng.normal(size=(B, 3)), rng.normal(size=(B, 3)), rng.normal(size=(B, 3)),
              rng.uniform(size=B), rng.uniform(size=(B, 7)), rng.uniform(size=B),
              rng.normal(size=(B, 3)), False)
    chans = Channels(Channel(0, system_matrices(_filters(rng, 2, B))),
                     Channel(1, system_matrices(_filters(rng, 1, B))))
    for b in range(B):
        m = member_law(law, chans, b)
        assert m.kp == tuple(law.kp[b]) and m.ki == tuple(law.ki[b]) and m.kd == tuple(law.kd[b])
        assert m.lam2 == law.lam2[b] and m.k0 == law.k0[b] and m.qt == tuple(law.qt[b])
        assert (m.i_kind, m.d_kind) == (0, 1)
        np.testing.assert_array_equal(m.i_S, chans.i.S[b])
        np.testing.assert_array_equal(m.d_S, chans.d.S[b])
