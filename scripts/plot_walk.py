#!/usr/bin/python3
"""Fig. 8 analogue from biped_sim --walk logs (docs/locomotion.md): body and foot tracking while
walking, RD-WBC against FD-WBC, with the gait diagram.

    /usr/bin/python3 scripts/plot_walk.py LOG_DIR [OUT_PNG]   (default: docs/img/walk_tracking.png)

LOG_DIR holds rd_log.csv and/or fd_log.csv of `biped_sim --walk ... --out LOG_DIR`. Panels: forward
velocity against the planner's ramped command, pelvis height against its reference, body pitch,
the sole heights against their references (left, right), and the contact phase (gait diagram,
filled where a foot is in contact). Uses Debian's python3-matplotlib (run with /usr/bin/python3).
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

LABEL = {"rd": "RD-WBC", "fd": "FD-WBC", "dmc": "DMC"}
COLOR = {"rd": "tab:blue", "fd": "tab:orange", "dmc": "tab:green"}
# contact of (left, right) per mode: DS, LS, RS, NS
CONTACT = {0: (1, 1), 1: (1, 0), 2: (0, 1), 3: (0, 0)}


def main():
    if len(sys.argv) < 2:
        print(__doc__)
        return 2
    src = sys.argv[1]
    out = sys.argv[2] if len(sys.argv) > 2 else os.path.join(os.path.dirname(__file__), "..", "docs", "img",
                                                             "walk_tracking.png")
    logs = {c: np.genfromtxt(os.path.join(src, c + "_log.csv"), delimiter=",", names=True)
            for c in ["rd", "fd", "dmc"] if os.path.exists(os.path.join(src, c + "_log.csv"))}
    if not logs:
        print("no walk logs in", src)
        return 1
    first = next(iter(logs.values()))
    fig, ax = plt.subplots(5, 1, figsize=(9, 10), sharex=True,
                           gridspec_kw={"height_ratios": [1, 1, 1, 1.4, 0.5]})
    ax[0].plot(first["t"], first["v_cmd"], "k--", lw=1, label="command (ramped)")
    ax[1].plot(first["t"], 1e3 * first["pz_ref"], "k--", lw=1, label="reference (first log)")
    for side, ls in (("l", "-"), ("r", ":")):
        ax[3].plot(first["t"], 1e3 * first[side + "_sole_ref_z"], "k", ls=ls, lw=1, label=f"{side} sole reference")
    for c, d in logs.items():
        ax[0].plot(d["t"], d["vx"], color=COLOR[c], lw=0.8, label=LABEL[c])
        ax[1].plot(d["t"], 1e3 * d["pz"], color=COLOR[c], lw=0.8, label=LABEL[c])
        ax[2].plot(d["t"], np.degrees(d["pitch"]), color=COLOR[c], lw=0.8, label=LABEL[c])
        for side, ls in (("l", "-"), ("r", ":")):
            ax[3].plot(d["t"], 1e3 * d[side + "_sole_z"], color=COLOR[c], ls=ls, lw=0.8, label=f"{LABEL[c]} {side} sole")
    mode = first["mode"].astype(int)
    for k, y in ((0, 1.0), (1, 0.0)):
        on = np.array([CONTACT.get(m, (0, 0))[k] for m in mode], dtype=bool)
        ax[4].fill_between(first["t"], y, y + 0.8, where=on, step="post", color="0.3")
    ax[4].set_yticks([0.4, 1.4])
    ax[4].set_yticklabels(["right", "left"])
    ax[0].set_ylabel("v_x [m/s]")
    ax[1].set_ylabel("pelvis z [mm]")
    ax[2].set_ylabel("pitch [deg]")
    ax[3].set_ylabel("sole z [mm]")
    ax[4].set_ylabel("contact")
    ax[4].set_xlabel("time [s]")
    for a in ax[:4]:
        a.legend(fontsize=7, ncol=3, loc="upper left")
    ax[0].set_title("walking in MuJoCo (biped_sim --walk), body and foot tracking", fontsize=9)
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    fig.savefig(out, dpi=100)
    print("wrote", os.path.normpath(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
