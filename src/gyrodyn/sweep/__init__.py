"""Parameter sweeps: stability charts over named parameter axes, chunked, resumable, distributable."""

from gyrodyn.sweep.adaptive import run_adaptive
from gyrodyn.sweep.chart import DEFAULTS, TwoRotorChart, assemble, evaluate_chunk, run_chart
from gyrodyn.sweep.grid import PARAMETERS, Axis, Parameter

__all__ = [
    "DEFAULTS",
    "PARAMETERS",
    "Axis",
    "Parameter",
    "TwoRotorChart",
    "assemble",
    "evaluate_chunk",
    "run_adaptive",
    "run_chart",
]
