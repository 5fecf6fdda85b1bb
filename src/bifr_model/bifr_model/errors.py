"""Errors raised by bifr_model.

Every error a user can provoke with a configuration file, a CSV file or an argument is one
of these, with a message that names the offending field, its value and what is allowed.
"""

from __future__ import annotations


class BifrModelError(Exception):
    """Base class of every error raised on purpose by bifr_model."""


class ConfigError(BifrModelError, ValueError):
    """A configuration value is missing, of the wrong type or outside its allowed range."""


class InputError(BifrModelError, ValueError):
    """An array or data file handed to a function is malformed (shape, NaN, ordering)."""


class FitError(BifrModelError, RuntimeError):
    """The parameter identification could not produce a result."""


class ConvergenceError(BifrModelError, RuntimeError):
    """An iterative solution of the model (e.g. the induced inflow) did not converge."""
