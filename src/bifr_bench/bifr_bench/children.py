"""Child processes that end with their parent, started without ``preexec_fn``.

A child of a launch, of the experiment series or of a test must never outlive its parent
(a killed parent would leave nodes publishing on a domain the next run reserves). Linux's
parent-death signal (``prctl(PR_SET_PDEATHSIG)``) does it, but setting it from Python in
the child needs ``preexec_fn``, which Python documents as unsafe when the parent runs
threads (the child can deadlock before ``exec``). util-linux's ``setpriv --pdeathsig``
sets it after the fork in a program of its own and then ``exec``s the command, so the child
keeps its pid and the parent forks with nothing but ``subprocess``'s own safe path.
"""

from __future__ import annotations

import errno
import os
import shutil
from collections.abc import Mapping, Sequence
from functools import cache


@cache
def _setpriv() -> str | None:
    return shutil.which('setpriv')


def _check_executable(program: str, cwd: str | os.PathLike[str] | None,
                      env: Mapping[str, str] | None) -> None:
    """Raise the OSError exec would raise for ``program``: the wrapper would only exit 127."""
    if os.sep in program:
        path = os.path.join(cwd, program) if cwd is not None else program
        if not os.path.exists(path):
            raise FileNotFoundError(errno.ENOENT, os.strerror(errno.ENOENT), program)
        if os.path.isdir(path) or not os.access(path, os.X_OK):
            raise PermissionError(errno.EACCES, os.strerror(errno.EACCES), program)
        return
    search = (env if env is not None else os.environ).get('PATH', os.defpath)
    if shutil.which(program, path=search) is None:
        raise FileNotFoundError(errno.ENOENT, os.strerror(errno.ENOENT), program)


def dying_with_parent(argv: Sequence[str], cwd: str | os.PathLike[str] | None = None,
                      env: Mapping[str, str] | None = None,
                      ignore_sigint: bool = False) -> list[str]:
    """The command line that runs ``argv`` so that it gets SIGTERM when its parent dies.

    Where ``setpriv`` is missing (not Linux), ``argv`` unchanged.

    Args:
        argv: the command.
        cwd: the child's working directory (where a relative ``argv[0]`` is looked up).
        env: the child's environment (its PATH finds ``argv[0]``).
        ignore_sigint: the command starts with SIGINT ignored (a disposition ``exec``
            keeps), set by ``/bin/sh``'s ``trap`` just before it execs the command.

    Raises:
        OSError: ``argv[0]`` cannot be executed (as ``subprocess.Popen`` would raise it).
    """
    argv = [os.fspath(a) for a in argv]
    _check_executable(argv[0], cwd, env)
    if ignore_sigint:
        argv = ['/bin/sh', '-c', 'trap "" INT; exec "$@"', 'sh', *argv]
    setpriv = _setpriv()
    return argv if setpriv is None else [setpriv, '--pdeathsig', 'TERM', '--', *argv]
