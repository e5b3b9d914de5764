"""analysis.lyapunov: symbolic Lyapunov checks and verified stability certificates."""

from .lmi import LMICertificate, lmi_certificate
from .matignon import MatignonProof, RootDisc, exact_matignon, pseudo_polynomial_exact

__all__ = [
    "LMICertificate",
    "lmi_certificate","MatignonProof", "RootDisc", "exact_matignon", "pseudo_polynomial_exact"]
