"""Errors of the lab-file readers."""


class LabFileError(ValueError):
    """A lab export that cannot be read: names the file, the line and what was expected."""
