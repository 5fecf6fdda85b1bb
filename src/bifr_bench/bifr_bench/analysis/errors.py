"""Errors of the analysis tools."""

from __future__ import annotations


class AnalysisError(ValueError):
    """A bag or an option that cannot be analysed; the message says which and why."""
