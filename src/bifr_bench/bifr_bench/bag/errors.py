"""Errors of the bag tools."""

from __future__ import annotations


class BagError(Exception):
    """A bag that cannot be written, read, played or recovered; the message is for the user."""
