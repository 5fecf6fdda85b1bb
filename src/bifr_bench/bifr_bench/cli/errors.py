"""Errors of the command-line tool."""

from __future__ import annotations


class CliError(Exception):
    """A failure to report to the user as ``bifr VERB: message`` and exit status 1."""
