"""Children started through ``dying_with_parent`` end when their parent is killed."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import psutil
import pytest

from bifr_bench.children import dying_with_parent


def test_a_child_gets_sigterm_when_its_parent_is_killed(tmp_path: Path) -> None:
    # The parent runs threads when it forks: the case preexec_fn is unsafe for.
    parent_code = textwrap.dedent("""
        import subprocess, sys, threading, time
        from bifr_bench.children import dying_with_parent
        for _ in range(4):
            threading.Thread(target=time.sleep, args=(600,), daemon=True).start()
        child = subprocess.Popen(dying_with_parent([sys.executable, '-c',
                                                    'import time; time.sleep(600)']))
        print(child.pid, flush=True)
        time.sleep(600)
    """)
    parent = subprocess.Popen([sys.executable, '-c', parent_code], stdout=subprocess.PIPE,
                              text=True)
    try:
        assert parent.stdout is not None
        child = psutil.Process(int(parent.stdout.readline()))
        # setpriv sets the signal and then execs the command: the same pid runs Python.
        # (psutil caches exe(): read the link afresh.)
        deadline = time.monotonic() + 30
        while 'python' not in Path(os.readlink(f'/proc/{child.pid}/exe')).name:
            assert time.monotonic() < deadline, 'setpriv did not exec the command'
            time.sleep(0.01)
        parent.send_signal(signal.SIGKILL)
        parent.wait(timeout=30)
        # (Its exit code goes to whoever adopted it, not to this test.)
        _, alive = psutil.wait_procs([child], timeout=30)
        assert not alive, 'the child outlived its killed parent'
    finally:
        parent.kill()


def test_an_unrunnable_command_raises_as_popen_would(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError):
        dying_with_parent(['bifr-no-such-program'])
    with pytest.raises(FileNotFoundError):
        dying_with_parent([str(tmp_path / 'missing')])
    script = tmp_path / 'not_executable'
    script.write_text('#!/bin/sh\n')
    with pytest.raises(PermissionError):
        dying_with_parent([str(script)])
    # A relative path is looked up in the child's working directory.
    script.chmod(0o755)
    assert dying_with_parent(['./not_executable'], cwd=tmp_path)[-1] == './not_executable'


def test_a_child_can_start_with_sigint_ignored() -> None:
    probe = 'import signal; print(signal.getsignal(signal.SIGINT) is signal.SIG_IGN)'
    # Without ignore_sigint the child keeps what exec passes on: SIG_IGN if this process
    # ignores SIGINT itself (a test run started in the background by a non-interactive
    # shell does), the default otherwise (a handler is reset by exec).
    inherited = str(signal.getsignal(signal.SIGINT) is signal.SIG_IGN)
    for ignore, expected in ((True, 'True'), (False, inherited)):
        argv = dying_with_parent([sys.executable, '-c', probe], ignore_sigint=ignore)
        assert subprocess.run(argv, capture_output=True, text=True,
                              check=True).stdout.strip() == expected
