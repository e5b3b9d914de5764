"""analysis.lyapunov: symbolic Lyapunov checks and verified stability certificates."""

from .lmi import LMICertificate, lmi_certificate
from .matignon import MatignonProof, RootDisc, exact_matignon, pseudo_polynomial_exact
from .pid import PIDArgument, paper_pid, routh_conditions
from .symbolic import Counterexample, LyapunovCheck, check, quadratic_form_verdict

__all__ = [
    "PIDArgument",
    "paper_pid",
    "routh_conditions",
    "Counterexample",
    "LyapunovCheck",
    "check",
    "quadratic_form_verdict",
    "LMICertificate",
    "lmi_certificate","MatignonProof", "RootDisc", "exact_matignon", "pseudo_polynomial_exact"]
