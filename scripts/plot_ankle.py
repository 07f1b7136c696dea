#!/usr/bin/python3
"""Plots the CSV written by examples/ankle_mechanism (Debian's python3-matplotlib).

    scripts/plot_ankle.py ankle_workspace.csv docs/img

Writes ankle_motor_angles.png, ankle_conditioning.png and ankle_torque_map.png into the output
directory (shown in docs/ankle.md).
"""
import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def load(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    cols = {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}
    pitches = np.unique(cols["pitch_deg"])
    rolls = np.unique(cols["roll_deg"])
    grid = {}
    for k, v in cols.items():
        g = np.full((len(rolls), len(pitches)), np.nan)
        ip = np.searchsorted(pitches, cols["pitch_deg"])
        ir = np.searchsorted(rolls, cols["roll_deg"])
        g[ir, ip] = v
        grid[k] = g
    return pitches, rolls, grid


def panel(ax, pitches, rolls, z, title, unit, cmap="viridis"):
    m = ax.pcolormesh(pitches, rolls, z, shading="auto", cmap=cmap)
    cs = ax.contour(pitches, rolls, z, colors="k", linewidths=0.5)
    ax.clabel(cs, fontsize=7)
    ax.set_xlabel("ankle pitch [deg]")
    ax.set_ylabel("ankle roll [deg]")
    ax.set_title(title)
    plt.colorbar(m, ax=ax, label=unit)


def main():
    src = sys.argv[1] if len(sys.argv) > 1 else "ankle_workspace.csv"
    out = Path(sys.argv[2] if len(sys.argv) > 2 else "docs/img")
    out.mkdir(parents=True, exist_ok=True)
    p, r, g = load(src)

    fig, axs = plt.subplots(1, 2, figsize=(11, 4))
    panel(axs[0], p, r, np.degrees(g["motor_a"]), "motor A (long rod)", "deg", "coolwarm")
    panel(axs[1], p, r, np.degrees(g["motor_b"]), "motor B (short rod)", "deg", "coolwarm")
    fig.tight_layout()
    fig.savefig(out / "ankle_motor_angles.png", dpi=110)

    fig, ax = plt.subplots(figsize=(6, 4))
    panel(ax, p, r, g["cond"], "condition number of the actuator Jacobian J", "-")
    fig.tight_layout()
    fig.savefig(out / "ankle_conditioning.png", dpi=110)

    fig, axs = plt.subplots(1, 2, figsize=(11, 4))
    panel(axs[0], p, r, g["tau_pitch_max"], "max pure pitch torque (motor limits)", "N m")
    panel(axs[1], p, r, g["tau_roll_max"], "max pure roll torque (motor limits)", "N m")
    fig.tight_layout()
    fig.savefig(out / "ankle_torque_map.png", dpi=110)
    print("wrote", ", ".join(str(out / n) for n in ("ankle_motor_angles.png", "ankle_conditioning.png", "ankle_torque_map.png")))


if __name__ == "__main__":
    main()
