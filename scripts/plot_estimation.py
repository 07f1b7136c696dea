#!/usr/bin/env python3
"""Plots an estimator run against MuJoCo's ground truth: estimated vs true base velocity, roll /
pitch and height, and the drift of the unobservable x, y and yaw. The CSV comes from
tests/estimation/test_estimation_mujoco (build/estimation_mujoco_<imu>.csv) or from biped_sim --out
(<dir>/<controller>_estimate.csv); NAME (default estimation_mujoco) and TITLE are optional.

    /usr/bin/python3 scripts/plot_estimation.py build/estimation_mujoco_integrated.csv docs/img
    /usr/bin/python3 scripts/plot_estimation.py /tmp/walk/rd_estimate.csv docs/img estimation_walk "walking"
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def load(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def main():
    if len(sys.argv) < 3:
        print(__doc__)
        return 2
    d = load(sys.argv[1])
    out = sys.argv[2]
    os.makedirs(out, exist_ok=True)
    t = d["t"]
    deg = 180 / math.pi
    fig, ax = plt.subplots(5, 1, figsize=(9, 12), sharex=True)
    for k, c in zip(("vx", "vy", "vz"), ("C0", "C1", "C2")):
        ax[0].plot(t, d[k], c, lw=1.2, label=f"{k} true")
        ax[0].plot(t, d[k + "_est"], c + "--", lw=1.0, label=f"{k} estimate")
    ax[0].set_ylabel("base velocity [m/s]")
    for k, c in zip(("roll", "pitch"), ("C0", "C1")):
        ax[1].plot(t, [x * deg for x in d[k]], c, lw=1.2, label=f"{k} true")
        ax[1].plot(t, [x * deg for x in d[k + "_est"]], c + "--", lw=1.0, label=f"{k} estimate")
    ax[1].set_ylabel("[deg]")
    ax[2].plot(t, d["z"], "C0", lw=1.2, label="height true")
    ax[2].plot(t, d["z_est"], "C0--", lw=1.0, label="height estimate")
    ax[2].set_ylabel("[m]")
    ax[3].plot(t, [math.hypot(a - b, c - e) for a, b, c, e in zip(d["vx_est"], d["vx"], d["vy_est"], d["vy"])],
               "C3", lw=1.0, label="|v_xy error|")
    ax[3].plot(t, [abs(a - b) for a, b in zip(d["vz_est"], d["vz"])], "C4", lw=1.0, label="|v_z error|")
    ax[3].set_ylabel("[m/s]")
    ax[4].plot(t, [x * 1e3 for x in d["xy_drift"]], "C5", lw=1.0, label="x-y drift [mm]")
    ax[4].plot(t, [x * deg * 100 for x in d["yaw_drift"]], "C6", lw=1.0, label="yaw drift [0.01 deg]")
    ax[4].set_ylabel("unobservable")
    ax[4].set_xlabel("t [s]")
    for a in ax:
        a.grid(alpha=0.3)
        a.legend(fontsize=7, ncol=3, loc="upper right")
    name = sys.argv[3] if len(sys.argv) > 3 else "estimation_mujoco"
    title = sys.argv[4] if len(sys.argv) > 4 else "pushes at 2 s and 4 s"
    ax[0].set_title(f"EKF (IMU + leg kinematics) on simulated sensors vs MuJoCo ground truth; {title}")
    fig.tight_layout()
    path = os.path.join(out, name + ".png")
    fig.savefig(path, dpi=110)
    print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
