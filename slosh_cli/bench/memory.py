"""The peak memory a benchmark reports for a process it started (docs/performance.md)."""

from __future__ import annotations

import resource
import sys


def peak_rss_mib() -> float:
    """This process's peak resident set size [MiB] since it began running its program.

    Linux: ``VmHWM`` of ``/proc/self/status``, the high-water mark of the process's own address
    space. Not ``getrusage(RUSAGE_SELF).ru_maxrss``: Linux carries that over an ``exec`` from
    the address space the process had before it (``exec_mmap``), which for a child of
    ``subprocess`` is its parent's (vfork) or a copy of it (fork), so a run started by a
    benchmark that holds 1 GB reported at least 1 GB. Elsewhere ``ru_maxrss`` (kB on Linux and
    the BSDs; bytes on macOS)."""
    try:
        with open("/proc/self/status", encoding="ascii") as f:
            for line in f:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    r = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return r / 2**20 if sys.platform == "darwin" else r / 1024.0
