"""fotf: fractional-order transfer functions for python-control.

A fractional transfer function is a ratio of sums of terms ``a_k s^alpha_k``
with real orders. :class:`FOTF` evaluates exactly on the principal branch,
answers stability questions with Matignon's theorem, computes margins and
norms on the exact frequency response, and turns itself into ordinary
python-control systems through rational approximations.
"""

from .config import defaults, get_default, reset_defaults, set_defaults

# --- core: the FOTF class, parsing, arithmetic, stability -------------------
from .core import FOTF
from .interconnect import feedback, parallel, series
from .parse import FOTFParseError, fotf, parse
# --- end core ---------------------------------------------------------------

# --- frequency: margins and norms -------------------------------------------
# --- end frequency ----------------------------------------------------------

# --- approximations, FOPID, discretisation ----------------------------------
# --- end approximations -----------------------------------------------------

# --- time domain: Mittag-Leffler, responses, FDEs, streaming operators ------
# --- end time domain --------------------------------------------------------

__all__ = [name for name in dir() if not name.startswith("_")]
