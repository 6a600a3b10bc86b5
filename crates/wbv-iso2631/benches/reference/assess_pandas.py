"""The script a user would write instead of `wbv assess`: pandas read_csv, scipy sosfilt with the
ISO 8041-1 weightings (Wd on x and y, Wk on z) by the bilinear transform, then a_w, VDV and MTVV
(1 s running r.m.s.). It is the speed reference of docs/performance.md, not an accuracy one
(the bilinear transform warps the band edges; wbv's weighting is fitted to the analog response).

    python3 assess_pandas.py big.csv
"""
import sys
import time

import numpy as np
import pandas as pd
from scipy import signal


def weighting(f1, f2, f3, f4, q4, f5, f6, q5, q6, k, fs):
    """ISO 8041-1 band-limiting, a-v transition and upward step as one analog polynomial."""
    w = lambda f: 2 * np.pi * f
    q1 = q2 = 1 / np.sqrt(2)
    num = np.array([1.0, 0.0, 0.0])  # high-pass s^2
    den = np.array([1.0, w(f1) / q1, w(f1) ** 2])
    num = np.polymul(num, [w(f2) ** 2])
    den = np.polymul(den, [1.0, w(f2) / q2, w(f2) ** 2])
    if f3:
        num = np.polymul(num, [w(f4) ** 2 / w(f3), w(f4) ** 2])
        den = np.polymul(den, [1.0, w(f4) / q4, w(f4) ** 2])
    if f5:
        num = np.polymul(num, np.array([1.0, w(f5) / q5, w(f5) ** 2]) * (w(f6) / w(f5)) ** 2)
        den = np.polymul(den, [1.0, w(f6) / q6, w(f6) ** 2])
    b, a = signal.bilinear(k * num, den, fs)
    return signal.tf2sos(b, a)


def metrics(x, sos, fs):
    y = signal.sosfilt(sos, x)
    aw = np.sqrt(np.mean(y * y))
    vdv = np.sum(y ** 4 / fs) ** 0.25
    n = int(round(fs))
    c = np.concatenate(([0.0], np.cumsum(y * y)))
    mtvv = np.sqrt(np.max(c[n:] - c[:-n]) / n)
    return aw, vdv, mtvv


def main(path):
    t0 = time.perf_counter()
    df = pd.read_csv(path)
    fs = 1.0 / np.mean(np.diff(df["t"].to_numpy()))
    wd = weighting(0.4, 100.0, 2.0, 2.0, 0.63, None, None, None, None, 1.0, fs)
    wk = weighting(0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 3.35, 0.91, 0.91, 1.0, fs)
    for col, sos in (("x", wd), ("y", wd), ("z", wk)):
        aw, vdv, mtvv = metrics(df[col].to_numpy() - 0.0, sos, fs)
        print(f"{col}: a_w {aw:.4f} m/s2, VDV {vdv:.3f} m/s1.75, MTVV {mtvv:.4f} m/s2")
    print(f"{time.perf_counter() - t0:.3f} s inside the script")


if __name__ == "__main__":
    main(sys.argv[1])
