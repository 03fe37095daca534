"""Density of the last snapshot of a 1D Sod run against the exact Riemann solution.

usage: plot.py OUT_DIR GAMMA PNG
The exact solver follows Toro (2009), "Riemann Solvers and Numerical Methods for Fluid
Dynamics", ch. 4 (pressure function, Newton iteration for p*, wave sampling). Standalone:
imports nothing from the repository. Prints the L1 density error in [0.5, 1.5].
"""
import glob
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def pressure_function(p, rho, pk, g):
    """Toro eq. 4.6-4.7: f_K(p) and its derivative."""
    c = np.sqrt(g * pk / rho)
    if p > pk:  # shock
        a, b = 2.0 / ((g + 1) * rho), (g - 1) / (g + 1) * pk
        f = (p - pk) * np.sqrt(a / (p + b))
        df = np.sqrt(a / (b + p)) * (1 - 0.5 * (p - pk) / (b + p))
    else:  # rarefaction
        f = 2 * c / (g - 1) * ((p / pk) ** ((g - 1) / (2 * g)) - 1)
        df = (p / pk) ** (-(g + 1) / (2 * g)) / (rho * c)
    return f, df


def solve(left, right, g):
    (rl, ul, pl), (rr, ur, pr) = left, right
    p = 0.5 * (pl + pr)
    for _ in range(100):
        fl, dfl = pressure_function(p, rl, pl, g)
        fr, dfr = pressure_function(p, rr, pr, g)
        dp = (fl + fr + ur - ul) / (dfl + dfr)
        p = max(p - dp, 1e-12)
        if abs(dp) < 1e-14 * p:
            break
    fl, _ = pressure_function(p, rl, pl, g)
    fr, _ = pressure_function(p, rr, pr, g)
    return p, 0.5 * (ul + ur) + 0.5 * (fr - fl)


def sample(s, left, right, g, ps, us):
    """Density at x/t = s (Toro sec. 4.5)."""
    (rl, ul, pl), (rr, ur, pr) = left, right
    gm = (g - 1) / (g + 1)
    if s <= us:
        cl = np.sqrt(g * pl / rl)
        if ps > pl:
            sl = ul - cl * np.sqrt((g + 1) / (2 * g) * ps / pl + (g - 1) / (2 * g))
            return rl if s < sl else rl * (ps / pl + gm) / (gm * ps / pl + 1)
        head, tail = ul - cl, us - cl * (ps / pl) ** ((g - 1) / (2 * g))
        if s < head:
            return rl
        if s > tail:
            return rl * (ps / pl) ** (1 / g)
        return rl * (2 / (g + 1) + gm / cl * (ul - s)) ** (2 / (g - 1))
    cr = np.sqrt(g * pr / rr)
    if ps > pr:
        sr = ur + cr * np.sqrt((g + 1) / (2 * g) * ps / pr + (g - 1) / (2 * g))
        return rr if s > sr else rr * (ps / pr + gm) / (gm * ps / pr + 1)
    head, tail = ur + cr, us + cr * (ps / pr) ** ((g - 1) / (2 * g))
    if s > head:
        return rr
    if s < tail:
        return rr * (ps / pr) ** (1 / g)
    return rr * (2 / (g + 1) - gm / cr * (ur - s)) ** (2 / (g - 1))


def main():
    out, gamma, png = sys.argv[1], float(sys.argv[2]), sys.argv[3]
    last = sorted(glob.glob(out + "/snapshot_*.h5"))[-1]
    with h5py.File(last, "r") as f:
        t = float(np.atleast_1d(f["Header"].attrs["Time"])[0])
        x = f["PartType0/Coordinates"][:, 0]
        rho = f["PartType0/Densities"][:]
        m = f["PartType0/Masses"][:]
    left, right = (1.0, 0.0, 1.0), (0.125, 0.0, 0.1)
    ps, us = solve(left, right, gamma)
    x0 = 1.0
    xs = np.linspace(0.5, 1.5, 2001)
    exact = [sample((xx - x0) / t, left, right, gamma, ps, us) for xx in xs]
    window = (x > 0.5) & (x < 1.5)
    vol = m[window] / rho[window]
    ex_p = np.array([sample((xx - x0) / t, left, right, gamma, ps, us) for xx in x[window]])
    l1 = np.sum(vol * np.abs(rho[window] - ex_p)) / np.sum(vol)
    plt.figure(figsize=(7, 4.5))
    plt.plot(xs, exact, "k-", lw=1.2, label="exact (Toro)")
    plt.plot(x[window], rho[window], ".", ms=3, color="C0", label=f"SPH, {len(x)} particles")
    plt.xlabel("x")
    plt.ylabel("density")
    plt.title(f"Sod shock tube, gamma = {gamma:.4g}, t = {t:.3g}: L1 = {l1:.4f}, p* = {ps:.4f}")
    plt.legend()
    plt.tight_layout()
    plt.savefig(png, dpi=120)
    print(f"sod: t = {t:.4g}, L1(rho) in [0.5,1.5] = {l1:.5f}, exact p* = {ps:.5f}")


if __name__ == "__main__":
    main()
