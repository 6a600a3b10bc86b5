#!/usr/bin/env python3
"""The usual Python way of assessing a record, to time `wbv assess` against.

    python3 reference_assess.py big.csv

Reads a t,x,y,z CSV with pandas, weights x and y with Wd and z with Wk (ISO 8041-1 analog
definitions made digital by the bilinear transform, applied as second-order sections with
scipy's sosfilt) and prints a_w, VDV and MTVV (1 s linear running r.m.s.) per axis. It is a
speed reference, not a second implementation of the standard: its filters are plain bilinear
designs, not wbv's. Time the whole process: /usr/bin/time -v python3 reference_assess.py big.csv
"""
import sys

import numpy as np
import pandas as pd
from scipy import signal

SQ2 = 1 / np.sqrt(2)
# f1, Q1, f2, Q2, f3, f4, Q4, f5, Q5, f6, Q6 (Hz; inf: the stage is absent), ISO 2631-1 Table 3.
PARAMS = {
    "Wk": (0.4, SQ2, 100.0, SQ2, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91),
    "Wd": (0.4, SQ2, 100.0, SQ2, 2.0, 2.0, 0.63, np.inf, None, np.inf, None),
}


def quad_roots(f, q):
    w = 2 * np.pi * f
    return list(np.roots([1.0, w / q, w * w]))


def weighting_sos(name, fs):
    f1, q1, f2, q2, f3, f4, q4, f5, q5, f6, q6 = PARAMS[name]
    zeros, poles, gain = [0.0, 0.0], quad_roots(f1, q1), 1.0  # high-pass band limit
    poles += quad_roots(f2, q2)  # low-pass band limit
    gain *= (2 * np.pi * f2) ** 2
    if np.isfinite(f4):  # acceleration-velocity transition
        w3, w4 = 2 * np.pi * f3, 2 * np.pi * f4
        zeros.append(-w3)
        poles += quad_roots(f4, q4)
        gain *= w4 * w4 / w3
    if np.isfinite(f5):  # upward step
        w5, w6 = 2 * np.pi * f5, 2 * np.pi * f6
        zeros += quad_roots(f5, q5)
        poles += quad_roots(f6, q6)
        gain *= (w6 * w6) / (w5 * w5)
    z, p, k = signal.bilinear_zpk(np.array(zeros), np.array(poles), gain, fs)
    return signal.zpk2sos(z, p, k)


def metrics(a, fs):
    a2 = a * a
    aw = np.sqrt(a2.mean())
    vdv = (np.sum(a2 * a2) / fs) ** 0.25
    n = int(round(fs))
    c = np.concatenate(([0.0], np.cumsum(a2)))
    mtvv = np.sqrt(np.max(c[n:] - c[:-n]) / n)
    return aw, vdv, mtvv


def main(path):
    df = pd.read_csv(path)
    t = df["t"].to_numpy()
    fs = (len(t) - 1) / (t[-1] - t[0])
    for axis, w in (("x", "Wd"), ("y", "Wd"), ("z", "Wk")):
        y = signal.sosfilt(weighting_sos(w, fs), df[axis].to_numpy())
        aw, vdv, mtvv = metrics(y, fs)
        print(f"{axis} ({w}): a_w {aw:.4f} m/s², VDV {vdv:.4f} m/s^1.75, MTVV {mtvv:.4f} m/s²")
    print(f"{len(t)} samples at {fs:.3f} Hz")


if __name__ == "__main__":
    main(sys.argv[1])
