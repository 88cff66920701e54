"""Notebook-style walk through keel from Python: float the PX121, plot its GZ curve, run the
A-frame lift and plot the wire tension against the static weight.

    python python/examples/px121_and_lift.py [OUT_DIR]

(run from the repository; writes px121_gz.png and lift_tension.png into OUT_DIR, default
results/python_example).
"""

import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import keel  # noqa: E402

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
out = sys.argv[1] if len(sys.argv) > 1 else os.path.join("results", "python_example")
os.makedirs(out, exist_ok=True)

# 1. The ship as loaded: floating condition and hydrostatics, as numbers.
ship = keel.load_ship(os.path.join(root, "specs", "vesseljs", "PX121.json"))
fc = ship.floating_condition()
print(f"{ship.name}: draft {fc['draft_m']:.3f} m, trim {fc['trim_m']:.3f} m")

# 2. The GZ curve.
gz = ship.gz(max_heel_deg=60, step_deg=1)
fig, ax = plt.subplots()
ax.plot(gz["heel_deg"], gz["gz_m"])
ax.set_xlabel("heel [deg]")
ax.set_ylabel("GZ [m]")
ax.set_title(f"{ship.name}: righting arm")
ax.grid(True)
fig.savefig(os.path.join(out, "px121_gz.png"), dpi=100)

# 3. The A-frame lift: a 5 t load paid out from 4 to 10 m in waves.
scene = keel.Scene.from_file(os.path.join(root, "scenes", "aframe_lift.json"))
result = keel.run(scene)
hook = result.summary["loads"]["load"]
print(f"lift: DAF {hook['daf']:.3f}, max tension {hook['max_tension_n'] / 1e3:.1f} kN, "
      f"{hook['slack_events']} slack events")
fig, ax = plt.subplots()
ax.plot(result.time, result["load.tension_n"] / 1e3, label="wire tension")
ax.axhline(hook["static_tension_n"] / 1e3, color="r", label="static m g")
ax.set_xlabel("t [s]")
ax.set_ylabel("tension [kN]")
ax.legend()
ax.grid(True)
fig.savefig(os.path.join(out, "lift_tension.png"), dpi=100)
print(f"plots in {out}")
