"""Errors of the command-line tool, and the checks of its numeric flags."""

from __future__ import annotations

import argparse
import math
import sys
from typing import NoReturn


class CliError(Exception):
    """A failure to report to the user as ``bifr VERB: message`` and exit status 1."""

    status = 1


class BadEnvironment(CliError):
    """Bad input in an environment variable (e.g. ROS_AUTOMATIC_DISCOVERY_RANGE): exit 2."""

    status = 2


class OneLineParser(argparse.ArgumentParser):
    """An argument parser whose errors are one line, ``bifr VERB: error: ...``, exit 2.

    argparse prints the whole usage first; the bench's rule for bad input is one line that
    names what is wrong and what is allowed (``--help`` still shows the usage).
    """

    def error(self, message: str) -> NoReturn:
        print(f'{self.prog}: error: {message}', file=sys.stderr, flush=True)
        sys.exit(2)


def finite_float(text: str) -> float:
    """A float flag that must be a finite number (``nan``, ``inf`` are refused).

    ``float('nan')`` passes every ``<= 0`` check and then stalls a timer or a deadline
    (``bag play -r nan`` publishes nothing and cannot be stopped), so it is refused where the
    flag is read.
    """
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a number") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"'{text}' is not a finite number")
    return value
