"""sipdem: 2D discrete element simulation of polygon particles discharged from a hopper.

The Python interface to the same library as the `sipdem` command line: cases load and
validate as in `sipdem run`, a Simulation steps the hopper run and shows its state as
NumPy arrays, and sipdem.study runs the CLI's studies. See docs/python.md.
"""
from ._sipdem import DecodeError, NumericalFailure, OutputError
from .case import Case, CaseError, load_case
from .simulation import PNG, Simulation
from . import study

__all__ = ["Case", "CaseError", "load_case", "Simulation", "PNG", "study", "OutputError", "NumericalFailure",
           "DecodeError"]
