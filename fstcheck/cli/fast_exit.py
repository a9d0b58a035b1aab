"""Ending the ``fstcheck`` process without the interpreter's teardown of its modules.

When a command has finished, Python's own exit frees every object of every module it loaded
(numba's compiled code, the pint registry, the pydantic schemas, numpy's arrays): 0.2 s of CPU
after a refused run, 0.3-0.4 s after a run that loaded the solver (measured on the team's 2-core
Xeon, docs/performance.md "Start-up and the size guard"), time in which the user waits for
nothing. :func:`exit_now` does what that exit must do - the ``atexit`` handlers (multiprocessing,
temporary directories, coverage, ...), then flushing stdout and stderr - and ends the process
with the command's exit code, skipping the teardown.

Only the program itself ends this way (``fstcheck`` or ``python -m fstcheck.cli``: ``main()``
called without arguments), and only when no other thread and no child process is alive (their
end is what the normal exit would wait for); otherwise, and under ``FSTCHECK_DEBUG``, the normal
exit. Every output file is complete before this point: they are written atomically
(:mod:`fstcheck.atomic`) by the commands themselves.
"""
from __future__ import annotations

import atexit
import os
import sys
import threading

__all__ = ["can_exit_now", "exit_now"]


def can_exit_now() -> bool:
    """True when ending the process at once loses nothing: the main thread alone, no child
    process of :mod:`multiprocessing` alive, not debugging, an ``atexit`` runner available."""
    if os.environ.get("FSTCHECK_DEBUG") or not hasattr(atexit, "_run_exitfuncs"):
        return False
    if threading.active_count() > 1:
        return False
    mp = sys.modules.get("multiprocessing")
    return mp is None or not mp.active_children()


def exit_now(code: int) -> None:
    """Run the ``atexit`` handlers, flush stdout and stderr, end the process with ``code``."""
    atexit._run_exitfuncs()  # the handlers the normal exit runs (private but stable CPython API)
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):  # a closed pipe or stream: nothing more can be written
            pass
    os._exit(code)
