"""analysis: loop analysis and the report, built on :mod:`fotf` and :mod:`uam`.

Later layers (Lyapunov checks, tuning and parameter sweeps) build on the result
objects defined here and in :mod:`fotf` / :mod:`uam`; nothing here keeps state.
"""

from .loop import Loop, LoopReport, Margins, NoCertificate, loop_report
from .loopplots import (
    critical_nyquist_plot,
    margin_bode_plot,
    nichols_chart,
    sensitivity_plot,
    wplane_plot,
)
from .loopspec import parse_controller, parse_loops
from .objectives import Scenario, objective
from .report import ReportResult, Section, write_report
from .sweeps import SweepError, sweep
from .tuning import TuneResult, tune

__all__ = [
    "Loop",
    "LoopReport",
    "NoCertificate",
    "Margins",
    "ReportResult",
    "Section",
    "loop_report",
    "write_report",
    "parse_loops",
    "parse_controller",
    "critical_nyquist_plot",
    "margin_bode_plot",
    "nichols_chart",
    "sensitivity_plot",
    "wplane_plot",
    "Scenario",
    "SweepError",
    "TuneResult",
    "objective",
    "sweep",
    "tune",
]
