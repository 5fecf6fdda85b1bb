"""Errors of the bag tools."""

from __future__ import annotations


class BagError(Exception):
    """A bag that cannot be written, read, played or recovered; the message is for the user."""


class UnknownTypeError(BagError):
    """A message type whose definition is not installed, so it cannot go into a bag."""
