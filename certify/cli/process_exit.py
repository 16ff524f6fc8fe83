"""Ending the ``certify`` process, without the interpreter's teardown when nothing needs it.

At exit CPython runs the atexit handlers, joins threads, clears every module and collects the
whole heap: 15-25 ms after ``certify check`` (numpy, flint and ~300 modules), a tenth of the
process.  When the command's work is complete and nothing is left for the teardown to do —
stdout and stderr flushed, no other thread alive, no atexit handler registered (logging,
multiprocessing, ``weakref.finalize``, coverage register one), no profiler or tracer
attached — the process ends with ``os._exit``; otherwise with ``sys.exit`` as usual.  Output
files are closed by the commands themselves (certify/io/output.py's atomic writers), never
left to the teardown.
"""

from __future__ import annotations

import atexit
import os
import sys
import threading
from typing import NoReturn

__all__ = ["teardown_needed", "exit_process"]


def teardown_needed() -> bool:
    """Whether the interpreter's normal exit still has work to do for this process."""
    count = getattr(atexit, "_ncallbacks", None)  # CPython's number of atexit handlers
    return (not callable(count) or count() != 0 or threading.active_count() != 1
            or sys.getprofile() is not None or sys.gettrace() is not None)


def exit_process(code: int) -> NoReturn:
    """Flush stdout and stderr and end the process with ``code`` (see the module docstring)."""
    try:
        sys.stdout.flush()
        sys.stderr.flush()
    except (OSError, ValueError):  # a closed or broken pipe: the normal exit reports it
        sys.exit(code)
    if teardown_needed():
        sys.exit(code)
    os._exit(code)
