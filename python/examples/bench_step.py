"""The cost of stepping keel from Python (issue 12's measurement): a Python call per step
against many steps in one call (the Rust loop), and keel.run against the command line on the
same scene. Medians of 5 repetitions, printed.

    python python/examples/bench_step.py [KEEL_BINARY]
"""

import os
import statistics
import subprocess
import sys
import tempfile
import time

import keel

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
scene_file = os.path.join(root, "scenes", "aframe_lift.json")
binary = sys.argv[1] if len(sys.argv) > 1 else os.path.join(root, "target", "release", "keel")
scene = keel.Scene.from_file(scene_file)
N = 3000


def per_step(one_by_one: bool) -> float:
    sim = keel.Simulation(scene)
    t0 = time.perf_counter()
    if one_by_one:
        for _ in range(N):
            sim.step()
    else:
        sim.step(N)
    return (time.perf_counter() - t0) / N


python = statistics.median(per_step(True) for _ in range(5))
rust = statistics.median(per_step(False) for _ in range(5))
print(f"per step: {python * 1e6:.1f} µs one Python call each, {rust * 1e6:.1f} µs in one call: "
      f"overhead {(python - rust) * 1e6:.2f} µs ({100 * (python - rust) / rust:.1f} %)")


def timed(f) -> float:
    t0 = time.perf_counter()
    f()
    return time.perf_counter() - t0


py_run = statistics.median(timed(lambda: keel.run(scene)) for _ in range(5))
with tempfile.TemporaryDirectory() as d:
    cli_run = statistics.median(
        timed(lambda: subprocess.run([binary, "run", scene_file, "--out", os.path.join(d, "r"),
                                      "--quiet"], check=True, capture_output=True))
        for _ in range(5))
print(f"aframe_lift: keel.run {py_run:.2f} s, keel run (writes files and plots) {cli_run:.2f} s")
