"""The matching integer program of paper Section 4.2.2: decisions, build, solve."""

from .decisions import check_decisions, normalise_decisions
from .program import Program, build_program
from .result import MatchingResult
from .solve import solve_matching

__all__ = ["check_decisions", "normalise_decisions", "Program", "build_program", "MatchingResult",
           "solve_matching"]
