#!/usr/bin/python3
"""Table IV analogue from two biped_sim --walk logs (docs/locomotion.md): per behaviour the RMSE
of RD-WBC's tracking error over FD-WBC's (the RMSE ratio) and the population standard deviation
(PSD) of the actual signal under each controller, over the walking part of the run.

  python3 scripts/table4.py DIR [--from T] [--to T]   # DIR holds rd_log.csv and fd_log.csv (ground truth)

Behaviours and their references (the log's columns): forward velocity v_x against the planner's
ramped command v_cmd, lateral position p_y and height p_z of the pelvis against its reference, body
pitch against 0, and the left ankle-pitch joint q_pitch, q̇_pitch (true state) against the reference
the tick before set for it (SPIK's joint target on the swing leg, else the WBC's predicted motion;
columns l_ankle_q, l_ankle_v, l_ankle_q_ref, l_ankle_v_ref). Standard library only.
"""
import csv
import math
import sys


def load(path, t0, t1):
    with open(path) as f:
        rows = [r for r in csv.DictReader(f) if t0 <= float(r["t"]) < t1]
    return rows


def stats(rows, actual, ref):
    err = [float(r[actual]) - (float(r[ref]) if ref else 0.0) for r in rows]
    x = [float(r[actual]) for r in rows]
    rmse = math.sqrt(sum(e * e for e in err) / len(err))
    mean = sum(x) / len(x)
    psd = math.sqrt(sum((v - mean) ** 2 for v in x) / len(x))
    return rmse, psd


def main():
    if len(sys.argv) < 2:
        print(__doc__)
        return 2
    d = sys.argv[1]
    t0 = float(sys.argv[sys.argv.index("--from") + 1]) if "--from" in sys.argv else 0.8
    t1 = float(sys.argv[sys.argv.index("--to") + 1]) if "--to" in sys.argv else math.inf
    rd, fd = load(d + "/rd_log.csv", t0, t1), load(d + "/fd_log.csv", t0, t1)
    print(f"Table IV analogue: {len(rd)} RD / {len(fd)} FD log rows from t = {t0} s to {t1} s")
    print("| behaviour | RMSE RD / FD | RMSE ratio RD/FD | PSD RD | PSD FD |")
    print("|---|---|---|---|---|")
    for name, actual, ref, unit, scale in [("v_x [m/s]", "vx", "v_cmd", "", 1.0),
                                             ("p_y [mm]", "py", "py_ref", "", 1e3),
                                             ("p_z [mm]", "pz", "pz_ref", "", 1e3),
                                             ("pitch [deg]", "pitch", None, "", 180 / math.pi),
                                             ("ankle q_pitch [deg]", "l_ankle_q", "l_ankle_q_ref", "", 180 / math.pi),
                                             ("ankle q̇_pitch [deg/s]", "l_ankle_v", "l_ankle_v_ref", "", 180 / math.pi)]:
        er, sr = stats(rd, actual, ref)
        ef, sf = stats(fd, actual, ref)
        print(f"| {name} | {er * scale:.3f} / {ef * scale:.3f} | {er / ef:.3f} | {sr * scale:.3f} | {sf * scale:.3f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
