"""The peak memory a benchmark reports for a run it starts (slosh_cli/bench/memory.py)."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

CHILD = (
    "import resource, numpy as np; from slosh_cli.bench.memory import peak_rss_mib; "
    "a = np.ones(2**27 // 8); "  # 128 MiB of its own, touched
    "print(peak_rss_mib(), resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024)"
)


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="Linux's exec and VmHWM")
def test_a_child_of_a_large_process_reports_its_own_peak():
    """A child started by a process that holds 600 MiB: its own peak (≈ 128 MiB of an array and
    the interpreter with numpy) — not its parent's size, which ``ru_maxrss`` carries over the
    exec."""
    held = np.ones(600 * 2**20 // 8)  # touched: resident
    r = subprocess.run([sys.executable, "-c", CHILD], capture_output=True, text=True, check=True)
    own, carried = map(float, r.stdout.split())
    assert held.sum() > 0
    # ru_maxrss (what the benchmarks reported before) gives ≥ 600 here: `carried`
    assert 128 <= own < 400, (own, carried)
