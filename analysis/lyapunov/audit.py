r"""An audit of the paper's FOPID Lyapunov proof (its eqs. 16-27), step by step.

Per axis, ``e`` is the tracking error, ``z_i = D^{-lambda} e`` (fractional
integral) and ``z_d = D^{mu} e`` (Caputo derivative), and eq. (18) reads
``e' = -k_p e - k_i z_i - k_d z_d``. Every claim of the proof is tested by
computation, never by typing in a verdict:

* operator identities on the power functions ``1, t, t^2`` with the power rule
  ``D^a t^b = Gamma(b + 1) / Gamma(b + 1 - a) t^(b - a)`` (Riemann-Liouville; the
  Caputo derivative first removes ``f(0)``; K. B. Oldham and J. Spanier, *The
  Fractional Calculus*, 1974, and I. Podlubny, *Fractional Differential
  Equations*, 1999), with ``lambda, mu`` exact rationals;
* algebraic steps by sympy expansion, inequalities by exact differences (with
  squares completed) and an exact rational search for a violating point;
* the conclusion against the loop itself: ``V_L`` along the closed-loop solution
  near ``t = 0``, the pseudo-state eigenvalues, and exact Matignon.

A step that fails carries a counterexample computed here.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from typing import Any

import sympy as sp

from .exact import decimal_rational

__all__ = ["AuditStep", "FOPIDAudit", "paper_fopid_audit"]


@dataclass(frozen=True)
class AuditStep:
    """One step of the audited proof.

    Parameters
    ----------
    step : str
        Where it is in the paper, e.g. ``"(21)"``.
    claim : str
        What the paper claims.
    holds : bool or None
        Whether it holds (``None``: not decided).
    reason : str
        Why, from the computation.
    counterexample : str
        A computed counterexample (empty if the step holds).

    Examples
    --------
    >>> from analysis.lyapunov import paper_fopid_audit
    >>> step = paper_fopid_audit().steps[2]
    >>> step.claim, step.holds
    ('dz_i/dt = e', False)
    """

    step: str
    claim: str
    holds: bool | None
    reason: str
    counterexample: str = ""


@dataclass(frozen=True)
class FOPIDAudit:
    """Outcome of :func:`paper_fopid_audit`.

    Parameters
    ----------
    steps : list of AuditStep
        The steps in the paper's order.
    gains : dict
        The gains and orders used (exact rationals).
    stability : MatignonProof
        Exact Matignon verdict on the loop's characteristic pseudo-polynomial.
    obstruction : QuadraticObstruction
        The eigenvector argument on the pseudo-state matrix.

    Examples
    --------
    >>> from analysis.lyapunov import paper_fopid_audit
    >>> audit = paper_fopid_audit()
    >>> audit.stability.stable, audit.obstruction.obstructed
    (True, True)
    """

    steps: list[AuditStep]
    gains: dict = field(repr=False)
    stability: Any = field(repr=False)
    obstruction: Any = field(repr=False)

    def to_markdown(self) -> str:
        """The audit as a Markdown table (step, claim, holds?, reason, counterexample).

        Returns
        -------
        str
            One row per step.

        Examples
        --------
        >>> from analysis.lyapunov import paper_fopid_audit
        >>> paper_fopid_audit().to_markdown().splitlines()[0]
        '| step | claim | holds? | reason | counterexample |'
        """
        def cell(x: str) -> str:
            return x.replace("|", "\\|").replace("*", "\\*")  # sympy's * is not emphasis

        # text columns aligned left (the report's tables right-align numbers by default)
        rows = ["| step | claim | holds? | reason | counterexample |",
                "|:---|:---|:---|:---|:---|"]
        for s in self.steps:
            mark = {True: "yes", False: "**no**", None: "undecided"}[s.holds]
            rows.append(f"| {s.step} | {cell(s.claim)} | {mark} | {cell(s.reason)} | "
                        f"{cell(s.counterexample) or '-'} |")
        return "\n".join(rows)

    def __str__(self) -> str:
        lines = []
        for s in self.steps:
            mark = {True: "holds", False: "FAILS", None: "undecided"}[s.holds]
            lines.append(f"{s.step:>10}  {mark:9}  {s.claim}")
            lines.append(f"{'':>21}{s.reason}")
            if s.counterexample:
                lines.append(f"{'':>21}counterexample: {s.counterexample}")
        return "\n".join(lines)


T = sp.Symbol("t", positive=True)


def _rl(f: sp.Expr, a: sp.Rational) -> sp.Expr:
    """Riemann-Liouville D^a of a sum of powers c t^b (b > -1); a < 0 integrates."""
    out = sp.Integer(0)
    for term in sp.Add.make_args(sp.expand(f)):
        c, b = term.as_coeff_exponent(T)
        arg = b + 1 - a
        if arg.is_integer and arg <= 0:
            continue  # 1/Gamma(non-positive integer) = 0
        out += c * sp.gamma(b + 1) / sp.gamma(arg) * T ** (b - a)
    return sp.expand(out)


def _caputo(f: sp.Expr, a: sp.Rational) -> sp.Expr:
    """Caputo D^a for 0 < a < 1: the Riemann-Liouville derivative of f - f(0)."""
    f0 = sp.limit(f, T, 0)
    return _rl(f - f0, a)


def _same(a: sp.Expr, b: sp.Expr) -> bool:
    return sp.simplify(sp.gammasimp(a - b)) == 0


def _fmt(x: sp.Expr) -> str:
    return str(sp.gammasimp(x)).replace("**", "^")


def _operator_steps(lam, mu) -> list[AuditStep]:
    tests = [sp.Integer(1), T, T**2]
    steps = []
    zi = {f: _rl(f, -lam) for f in tests}
    zd = {f: _caputo(f, mu) for f in tests}
    ok = all(_same(_caputo(zi[f], lam), f) for f in tests)
    steps.append(AuditStep(
        "after (16)", "e = D^lambda z_i, z_i = D^-lambda e", ok,
        "power rule: D^lambda D^-lambda t^b = t^b (z_i(0) = 0), checked on e = 1, t, t^2"
        if ok else "the power rule does not give e back"))
    e = T
    back = _caputo(zd[e], 1 - mu)
    steps.append(AuditStep(
        "after (16)", "e = D^(1-mu) z_d, z_d = D^mu e", _same(back, e),
        "D^(1-mu) D^mu e = de/dt (zero initial values), not e",
        f"e = t: z_d = {_fmt(zd[e])}, D^(1-mu) z_d = {_fmt(back)} != t"))
    one = sp.Integer(1)
    dzi = sp.diff(zi[one], T)
    steps.append(AuditStep(
        "after (20)", "dz_i/dt = e", _same(dzi, one),
        "d/dt D^-lambda e = D^(1-lambda) e, which is e only for lambda = 1",
        f"e = 1: dz_i/dt = {_fmt(dzi)} (= {float(dzi.subs(T, 1)):.4f} at t = 1), not 1"))
    steps.append(AuditStep(
        "after (20)", "dz_i/dt = D^lambda z_i", _same(dzi, _caputo(zi[one], lam)),
        "D^lambda z_i = e (first row), so this is the previous claim",
        f"e = 1: D^lambda z_i = {_fmt(_caputo(zi[one], lam))}, dz_i/dt = {_fmt(dzi)}"))
    dzd = sp.diff(zd[e], T)
    steps.append(AuditStep(
        "after (20)", "dz_d/dt = de/dt", _same(dzd, one),
        "d/dt D^mu e = D^(1+mu) e, not de/dt (which needs mu = 0)",
        f"e = t: dz_d/dt = {_fmt(dzd)} (= {float(dzd.subs(T, 1)):.4f} at t = 1), "
        "de/dt = 1"))
    ok = all(_same(_caputo(zd[f], 1 - mu), sp.diff(f, T)) for f in tests)
    steps.append(AuditStep(
        "after (20)", "D^(1-mu) z_d = de/dt (used in (22))", ok,
        "D^(1-mu) D^mu e = de/dt with zero initial values, checked on e = 1, t, t^2; it "
        "contradicts the claim e = D^(1-mu) z_d after (16)"))
    return steps


def _vl_steps(g) -> list[AuditStep]:
    ki, kd, lam, mu = g["ki"], g["kd"], g["lam"], g["mu"]
    steps = []
    ef, zif, zdf = (sp.Function(n)(T) for n in ("e", "z_i", "z_d"))
    VL = ef**2 / 2 + ki * zif**2 / 2 + kd * zdf**2 / 2
    chain = ef * ef.diff(T) + ki * zif * zif.diff(T) + kd * zdf * zdf.diff(T)
    steps.append(AuditStep("(20)", "dV_L/dt = e e' + k_i z_i z_i' + k_d z_d z_d'",
                           sp.simplify(VL.diff(T) - chain) == 0, "chain rule (sympy)"))
    e = T
    zi, zd = _rl(e, -lam), _caputo(e, mu)
    true = (e * sp.diff(e, T) + ki * zi * sp.diff(zi, T) + kd * zd * sp.diff(zd, T)).subs(T, 1)
    eq21 = (e**2 + ki * zi * _caputo(zi, lam) + kd * zd * _caputo(zd, 1 - mu)).subs(T, 1)
    steps.append(AuditStep(
        "(21)", "dV_L/dt = e^2 + k_i z_i D^lambda z_i + k_d z_d D^(1-mu) z_d",
        _same(true, eq21),
        "(20) has e e', not e^2, and z_i' != D^lambda z_i, z_d' != D^(1-mu) z_d (rows above)",
        f"e = t at t = 1: (20) gives {float(true):.4f}, (21) gives {float(eq21):.4f}"))
    eq22 = (e**2 + ki * zi * e + kd * zd * sp.diff(e, T)).subs(T, 1)
    steps.append(AuditStep(
        "(21)->(22)", "rewrite with D^lambda z_i = e and D^(1-mu) z_d = e'",
        _same(eq21, eq22),
        "both identities hold (rows 1 and 6): (22) equals (21), and inherits its errors"))
    return steps


def _quadratic_steps(g) -> tuple[list[AuditStep], sp.Expr]:
    kp, ki, kd = sp.symbols("k_p k_i k_d", positive=True)
    e, zi, zd = sp.symbols("e z_i z_d", real=True)
    edot = -kp * e - ki * zi - kd * zd  # eq. (18)
    num = {kp: g["kp"], ki: g["ki"], kd: g["kd"]}
    steps = []
    sub22 = sp.expand(e**2 + ki * zi * e + kd * zd * edot)
    eq23 = -kp * e**2 - kd**2 * zd**2 - kd * (1 + kp) * zd * e - ki * kd * zd * zi
    corrected = sp.expand(e * edot + ki * zi * e + kd * zd * edot)
    pt = {e: 1, zi: 0, zd: 0}
    steps.append(AuditStep(
        "(22)+(18)->(23)", "expanding gives -k_p e^2 - k_d^2 z_d^2 - k_d(1+k_p) z_d e "
        "- k_i k_d z_d z_i", sp.expand(sub22 - eq23) == 0,
        f"(22) as printed expands to {sub22}; with e e' in place of e^2 it is (23) "
        f"(difference {sp.expand(corrected - eq23)})",
        f"e = 1, z_i = z_d = 0 at the paper's gains: (22)+(18) = "
        f"{sub22.subs(pt).subs(num)}, (23) = {eq23.subs(pt).subs(num)}"))
    a, b = sp.symbols("a b", real=True)
    young = sp.factor((a**2 + b**2) / 2 - a * b)
    steps.append(AuditStep(
        "(24), (25)", "|a^T b| <= (a^T a + b^T b)/2 (Young)",
        young == (a - b) ** 2 / 2 and sp.factor((a**2 + b**2) / 2 + a * b) == (a + b) ** 2 / 2,
        f"(a^2 + b^2)/2 - ab = {young} >= 0 and (a^2 + b^2)/2 + ab = (a + b)^2/2 >= 0"))
    eq26 = (-kp * e**2 - kd**2 * zd**2 - kd * (1 + kp) / 2 * (zd**2 + e**2)
            - ki * kd / 2 * (zd**2 + zi**2))
    diff = sp.expand(eq23 - eq26)
    sos = kd * (1 + kp) / 2 * (zd - e) ** 2 + ki * kd / 2 * (zd - zi) ** 2
    grid = [0, 1, -1]
    worst = max(itertools.product(grid, repeat=3),
                key=lambda p: diff.subs(dict(zip((e, zi, zd), p, strict=True))).subs(num))
    wpt = dict(zip((e, zi, zd), worst, strict=True))
    violation = diff.subs(wpt).subs(num)
    is_sos = sp.expand(diff - sos) == 0
    holds26 = bool(violation <= 0)
    sos_num = sp.expand(sos.subs(num)) if is_sos else None
    if not holds26:
        why26 = ("the bound has the wrong sign: -c z_d e <= +c/2 (z_d^2 + e^2) for c > 0; "
                 f"(23) - (26) = {sos}" + (" >= 0, zero only for e = z_d = z_i" if is_sos
                                           else ""))
        ce26 = (f"e = {worst[0]}, z_i = {worst[1]}, z_d = {worst[2]}: (23) = "
                f"{eq23.subs(wpt).subs(num)}, (26) = {eq26.subs(wpt).subs(num)}")
    elif sos_num == 0:
        why26 = (f"(23) - (26) = {sos}, identically 0 at the given gains: the bound holds "
                 "with equality")
        ce26 = ""
    else:
        holds26 = None
        why26 = (f"undecided: (23) - (26) = {sos if is_sos else diff} has no violation on the "
                 "grid {0, 1, -1}^3, which proves nothing")
        ce26 = ""
    steps.append(AuditStep("(23)->(26)", "(23) <= (26)", holds26, why26, ce26))
    Kh = kp + kd / 2 * (1 + kp)
    Kzd = kd**2 + kd / 2 * (1 + kp) + ki * kd / 2
    Kzi = ki * kd / 2
    eq27 = -Kh * e**2 - Kzd * zd**2 - Kzi * zi**2
    k_vals = {"K_h": Kh.subs(num), "K_zd": Kzd.subs(num), "K_zi": Kzi.subs(num)}
    not_pos = [f"{k} = {v}" for k, v in k_vals.items() if not v > 0]
    algebra = sp.expand(eq26 - eq27) == 0
    steps.append(AuditStep(
        "(26)->(27)", "collecting terms, with K_h, K_zd, K_zi > 0",
        algebra and not not_pos,
        ("sympy expansion of (26) equals (27)" if algebra else
         "sympy expansion of (26) differs from (27)")
        + (f"; at the given gains {', '.join(f'{k} = {v}' for k, v in k_vals.items())}"
           + (" are all > 0" if not not_pos else f": not all > 0 ({', '.join(not_pos)})")),
        ", ".join(not_pos)))
    from .symbolic import _claim

    verdict, _, ce, M23 = _claim(-eq23.subs(num), (e, zi, zd), {}, {}, False,
                                 "dV_L/dt <= 0", 0)
    text = ""
    if ce is not None:
        pts = ", ".join(f"{k} = {v}" for k, v in ce.state.items())
        text = f"{pts}: (23) = {eq23.subs(num).subs(ce.state)} > 0 (given gains)"
    if verdict is True:
        why = ("Sylvester's criterion on the matrix of the quadratic form (23): every "
               "principal minor of -(23) is >= 0, so (23) <= 0 (negative semidefinite)")
    elif verdict is False:
        why = ("Sylvester's criterion on the matrix of the quadratic form (23): it is "
               "not negative semidefinite (a principal minor of -(23) is negative)")
    else:
        why = "undecided: Sylvester's criterion on (23) could not be decided exactly"
    steps.append(AuditStep(
        "(23)", "dV_L/dt = (23) <= 0 (what (26)-(27) are meant to show)",
        verdict, why, text))
    return steps, eq23


def _conclusion(g, stability, obstruction, indefinite: bool) -> AuditStep:
    kp, ki, kd, lam, mu = g["kp"], g["ki"], g["kd"], g["lam"], g["mu"]
    # closed-loop solution with e(0) = 1 near t = 0: e = 1 - k_p t + o(t)
    e = 1 - kp * T
    zi, zd = _rl(e, -lam), _caputo(e, mu)
    edot = -kp * e - ki * zi - kd * zd
    vdot = e * edot + ki * zi * sp.diff(zi, T) + kd * zd * sp.diff(zd, T)
    lead = sp.limit(sp.expand(vdot * T ** (1 - 2 * lam)), T, 0)
    t0 = sp.Rational(1, 10**4)
    gaps = []
    if indefinite:
        gaps.append("(23) is indefinite")
    gaps.append("V_L is not a function of the state (the operators have memory; the "
                f"pseudo-state has {len(stability.coefficients) - 1} components)")
    if obstruction.obstructed:
        gaps.append("no quadratic pseudo-state function exists "
                    f"({obstruction.reason.split(':')[0]})")
    verdict = {True: "The loop IS stable", False: "The loop is NOT asymptotically stable",
               None: "The loop's stability is undecided"}[stability.stable]
    reason = ("does not follow: " + "; ".join(gaps[:-1]) + ("; and " if len(gaps) > 1 else "")
              + gaps[-1] + f". {verdict}: {stability.reason}")
    rel = ">" if lead > 0 else ("=" if lead == 0 else "<")
    text = (f"along the solution with e(0) = 1, t^(1-2 lambda) dV_L/dt -> {_fmt(lead)} = "
            f"{float(lead):.4f} {rel} 0 as t -> 0+")
    if lead > 0:
        text += (f", so V_L rises at first (dV_L/dt ~ {float(vdot.subs(T, t0)):.1f} at "
                 "t = 1e-4 from e = 1 - k_p t)")
    return AuditStep(
        "conclusion", "dV_L/dt <= 0, so the loop is Lyapunov stable and (e, z_i, z_d) -> 0",
        bool(lead <= 0 and not indefinite and not obstruction.obstructed), reason, text)


def paper_fopid_audit(gains: dict | None = None) -> FOPIDAudit:
    """Audit the paper's FOPID Lyapunov proof step by step.

    See the module description. The gains and orders default to the paper's
    (:data:`uam.paper.GAINS`), read as exact decimals.

    Parameters
    ----------
    gains : dict, optional
        Overrides (keys ``kp, ki, kd, lam, mu``; orders in ``(0, 1)``).

    Returns
    -------
    FOPIDAudit
        ``.steps`` (each with ``holds``, ``reason``, ``counterexample``),
        ``.stability`` (exact Matignon on the loop) and ``.obstruction``.

    Raises
    ------
    ValueError
        For unknown keys or orders outside ``(0, 1)``.

    Examples
    --------
    >>> from analysis.lyapunov import paper_fopid_audit
    >>> audit = paper_fopid_audit()
    >>> [s.step for s in audit.steps if s.holds is False][:3]
    ['after (16)', 'after (20)', 'after (20)']
    >>> print(audit.steps[2].counterexample)
    e = 1: dz_i/dt = 1/(t^(9/10)*gamma(1/10)) (= 0.1051 at t = 1), not 1
    """
    from uam.paper import GAINS

    from .certify import certify, pseudo_state
    from .impossibility import quadratic_obstruction

    vals = dict(GAINS)
    for k, v in (gains or {}).items():
        if k not in vals:
            raise ValueError(f"gains keys must be among {sorted(GAINS)}, got {k!r}")
        vals[k] = v
    g = {k: sp.Rational(str(decimal_rational(v))) for k, v in vals.items()}
    for k in ("lam", "mu"):
        if not 0 < g[k] < 1:
            raise ValueError(f"{k} must be in (0, 1), got {vals[k]}")
    from analysis.paper_runs import paper_loop

    L = paper_loop("fopid", gains={k: float(v) for k, v in vals.items()}).L
    cert = certify(loop=L)
    A, _ = pseudo_state(L.feedback(1))
    obstruction = quadratic_obstruction(A)
    steps = _operator_steps(g["lam"], g["mu"]) + _vl_steps(g)
    quad, _ = _quadratic_steps(g)
    steps += quad
    indefinite = steps[-1].holds is False
    steps.append(_conclusion(g, cert.matignon, obstruction, indefinite))
    return FOPIDAudit(steps, g, cert.matignon, obstruction)
