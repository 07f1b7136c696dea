#!/usr/bin/python3
"""Plots of the biped_sim logs (docs/simulation.md), like Figs. 7 and 9 of the paper.

    /usr/bin/python3 scripts/plot_sim.py LOG_DIR [OUT_DIR]     (OUT_DIR default: docs/img)

LOG_DIR holds {rd,fd,dmc}_{log,events,summary}.csv and limits.csv written by
`biped_sim --controller C --out LOG_DIR`. Missing controllers are skipped. Writes
  sim_dmc_torques.png    Fig. 7: DMC's serial ankle torques and motor torques around the sagittal
                         (top) and coronal (bottom) pushes, with the limits
  sim_disturbance.png    Fig. 9 (middle): distribution of the max pitch deviation and the max forward
                         speed over the 20 drops, RD vs FD (and DMC)
  sim_tick_time.png      Fig. 9 (right): controller tick time around the drops, RD vs FD (and DMC)
  sim_tracking.png       pelvis y / z vs reference during the sway and the squat
Uses Debian's python3-matplotlib (run with /usr/bin/python3).
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

CONTROLLERS = ["rd", "fd", "dmc"]
LABEL = {"rd": "RD-WBC", "fd": "FD-WBC", "dmc": "DMC"}
COLOR = {"rd": "tab:blue", "fd": "tab:orange", "dmc": "tab:green"}


def load_log(path):
    return np.genfromtxt(path, delimiter=",", names=True)


def load_events(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def load_limits(path):
    with open(path) as f:
        return {r["joint"]: float(r["limit"]) for r in csv.DictReader(f)}


def window(log, t0, before=0.1, after=0.6):
    m = (log["t"] >= t0 - before) & (log["t"] <= t0 + after)
    return log[m], log["t"][m] - t0


def plot_dmc_torques(log, events, limits, out):
    kinds = [("sagittal", "sagittal push (2 kg at 5 m/s, +x)"), ("coronal", "coronal push (2 kg at 5 m/s, +y)")]
    fig, axes = plt.subplots(2, 2, figsize=(11, 6.5), sharex=True)
    for row, (kind, title) in enumerate(kinds):
        ev = [e for e in events if e["kind"] == kind]
        if not ev:
            continue
        w, t = window(log, float(ev[0]["t"]))
        ax = axes[row][0]
        for name, col, ls in [("l_ankle_pitch", "tab:red", "-"), ("l_ankle_roll", "tab:purple", "-"),
                              ("r_ankle_pitch", "tab:red", "--"), ("r_ankle_roll", "tab:purple", "--")]:
            ax.plot(t, w["tau_serial_" + name], color=col, ls=ls, label=name)
        for name, col in [("l_ankle_pitch", "tab:red"), ("l_ankle_roll", "tab:purple")]:
            for sgn in (1, -1):
                ax.axhline(sgn * limits[name], color=col, lw=0.8, ls=":")
        ax.set_title("DMC serial ankle torques, " + title, fontsize=9)
        ax.set_ylabel("torque [N m]")
        ax.legend(fontsize=7, ncol=2)
        ax = axes[row][1]
        for name, col, ls in [("l_motor_a", "tab:blue", "-"), ("l_motor_b", "tab:cyan", "-"),
                              ("r_motor_a", "tab:blue", "--"), ("r_motor_b", "tab:cyan", "--")]:
            ax.plot(t, w["tau_wbc_" + name], color=col, ls=ls, label=name + " (DMC)")
        ax.plot(t, w["tau_applied_l_motor_b"], color="k", lw=0.8, label="l_motor_b applied (drive clamp)")
        for sgn in (1, -1):
            ax.axhline(sgn * limits["l_motor_a"], color="k", lw=0.8, ls=":")
        ax.set_title("DMC motor torques J⁻ᵀ τ_serial, " + title, fontsize=9)
        ax.legend(fontsize=7, ncol=2)
    for ax in axes[1]:
        ax.set_xlabel("time from impact [s]")
    fig.suptitle("Fig. 7 analogue: DMC bounds only the serial torques; the limit is ±%.0f N m per motor"
                 % limits["l_motor_a"], fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def plot_disturbance(evs, out):
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    names = [c for c in CONTROLLERS if c in evs]
    for ax, key, ylabel in [(axes[0], "max_pitch_dev_deg", "max |pitch − pitch₀| [deg]"),
                            (axes[1], "max_vx", "max forward speed v_x [m/s]")]:
        data = [[float(e[key]) for e in evs[c] if e["kind"] == "drop"] for c in names]
        keep = [i for i, d in enumerate(data) if d]
        if not keep:
            continue
        ax.boxplot([data[i] for i in keep], labels=[LABEL[names[i]] for i in keep])
        for j, i in enumerate(keep):
            x = np.random.default_rng(0).normal(j + 1, 0.04, len(data[i]))
            ax.plot(x, data[i], "o", ms=3, alpha=0.6, color=COLOR[names[i]])
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
    n = max((len([e for e in evs[c] if e["kind"] == "drop"]) for c in names), default=0)
    fig.suptitle("Fig. 9 analogue: %d drops of a 5 kg ball (equivalent impulse on the torso)" % n, fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def plot_tick_time(logs, evs, out):
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    ax = axes[0]
    for c in CONTROLLERS:
        if c not in logs or c not in evs:
            continue
        drops = [float(e["t"]) for e in evs[c] if e["kind"] == "drop"]
        if not drops:
            continue
        w, t = window(logs[c], drops[0], before=0.2, after=0.8)
        ax.plot(t, w["tick_us"], lw=0.8, color=COLOR[c], label=LABEL[c])
    ax.axvline(0, color="k", lw=0.8, ls=":")
    ax.set_xlabel("time from the first drop [s]")
    ax.set_ylabel("controller tick [µs]")
    ax.set_yscale("log")
    ax.legend(fontsize=8)
    ax.set_title("tick time around an impact", fontsize=9)
    ax = axes[1]
    data, labels = [], []
    for c in CONTROLLERS:
        if c in logs:
            x = logs[c]["tick_us"]
            data.append(x[x > 0])
            labels.append(LABEL[c])
    if data:
        ax.boxplot(data, labels=labels, showfliers=True, flierprops={"markersize": 2})
        ax.set_yscale("log")
        ax.set_ylabel("controller tick [µs]")
        ax.set_title("all ticks (wall clock, shared machine)", fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def plot_tracking(logs, out):
    fig, axes = plt.subplots(2, 1, figsize=(9, 5), sharex=True)
    first = next((c for c in CONTROLLERS if c in logs), None)
    if first is None:
        return
    m = logs[first]["t"] <= 9.5
    axes[0].plot(logs[first]["t"][m], 1e3 * logs[first]["py_ref"][m], "k--", lw=1, label="reference")
    axes[1].plot(logs[first]["t"][m], 1e3 * (logs[first]["pz_ref"][m] - logs[first]["pz_ref"][0]), "k--", lw=1,
                 label="reference")
    for c in CONTROLLERS:
        if c not in logs:
            continue
        d = logs[c]
        m = d["t"] <= 9.5
        axes[0].plot(d["t"][m], 1e3 * d["py"][m], color=COLOR[c], lw=0.9, label=LABEL[c])
        axes[1].plot(d["t"][m], 1e3 * (d["pz"][m] - d["pz_ref"][0]), color=COLOR[c], lw=0.9, label=LABEL[c])
    axes[0].set_ylabel("pelvis y [mm]")
    axes[1].set_ylabel("pelvis z − z₀ [mm]")
    axes[1].set_xlabel("time [s]")
    axes[0].legend(fontsize=8, ncol=4)
    axes[0].set_title("sway (±3 cm in y, 0.5 Hz) then squat (±3 cm in z, 0.5 Hz)", fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def main():
    if len(sys.argv) < 2:
        print(__doc__)
        return 2
    src = sys.argv[1]
    dst = sys.argv[2] if len(sys.argv) > 2 else os.path.join(os.path.dirname(__file__), "..", "docs", "img")
    os.makedirs(dst, exist_ok=True)
    logs, evs = {}, {}
    for c in CONTROLLERS:
        p = os.path.join(src, c + "_log.csv")
        if os.path.exists(p):
            logs[c] = load_log(p)
            evs[c] = load_events(os.path.join(src, c + "_events.csv"))
    if not logs:
        print("no logs in", src)
        return 1
    limits = load_limits(os.path.join(src, "limits.csv"))
    written = []
    if "dmc" in logs:
        written.append(os.path.join(dst, "sim_dmc_torques.png"))
        plot_dmc_torques(logs["dmc"], evs["dmc"], limits, written[-1])
    written.append(os.path.join(dst, "sim_disturbance.png"))
    plot_disturbance(evs, written[-1])
    written.append(os.path.join(dst, "sim_tick_time.png"))
    plot_tick_time(logs, evs, written[-1])
    written.append(os.path.join(dst, "sim_tracking.png"))
    plot_tracking(logs, written[-1])
    for w in written:
        print("wrote", os.path.normpath(w))
    return 0


if __name__ == "__main__":
    sys.exit(main())
