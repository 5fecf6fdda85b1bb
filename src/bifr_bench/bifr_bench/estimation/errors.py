"""Errors of the estimator core.

Only the caller's mistakes raise (a setting out of range, an argument of the wrong kind).
Bad *data* never raises: it is dropped and counted in the diagnostics.
"""

from __future__ import annotations

from typing import Any


class EstimatorError(Exception):
    """Base class of the estimator core's errors."""


class SettingsError(EstimatorError, ValueError):
    """A setting out of its allowed range; the message names the setting and the range.

    Attributes:
        parameter: name of the setting, as spelled in ``EstimatorSettings``.
        value: the rejected value.
        allowed: human-readable allowed range, e.g. ``'> 0 m'``.
    """

    def __init__(self, parameter: str, value: Any, allowed: str):
        self.parameter = parameter
        self.value = value
        self.allowed = allowed
        super().__init__(f'estimator setting {parameter} = {value!r} is out of range: '
                         f'allowed {allowed}')
