"""Radial density of the last snapshot of a 3D Sedov run against the similarity solution.

usage: plot.py OUT_DIR PNG   (E = rho0 = 1, gamma 5/3, centre (0.5, 0.5, 0.5))
The similarity solution is integrated here from the strong-shock jump inward (RK4) in the
variables u = R' f(xi), rho = rho0 g(xi), p = rho0 R'^2 h(xi), xi = r/R, R ~ t^(2/5), from
mass, momentum and entropy conservation (Sedov 1959; Landau & Lifshitz sec. 106); xi0 follows
from the energy integral (1.15167 for gamma 5/3). Standalone: imports nothing from the repo.
"""
import glob
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def rhs(xi, y, g):
    f, gg, h = y
    w = f - xi
    df = (1.5 * f - h / (gg * w) * (3 - 2 * g * f / xi)) / (w - g * h / (gg * w))
    dg = (-2 * gg * f / xi - gg * df) / w
    dh = h * (3 / w + g * dg / gg)
    return np.array([df, dg, dh])


def similarity(g, n=20000, xi_min=1e-3):
    xi = np.linspace(1.0, xi_min, n)
    y = np.array([2 / (g + 1), (g + 1) / (g - 1), 2 / (g + 1)])
    out = [y]
    for k in range(n - 1):
        a, d = xi[k], xi[k + 1] - xi[k]
        k1 = rhs(a, y, g)
        k2 = rhs(a + d / 2, y + d / 2 * k1, g)
        k3 = rhs(a + d / 2, y + d / 2 * k2, g)
        k4 = rhs(a + d, y + d * k3, g)
        y = y + d / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        out.append(y)
    out = np.array(out)
    f, gg, h = out[:, 0], out[:, 1], out[:, 2]
    integrand = (0.5 * gg * f**2 + h / (g - 1)) * xi**2
    I = -np.trapz(integrand, xi)  # xi decreasing
    xi0 = (25 / (16 * np.pi * I)) ** 0.2
    return xi[::-1], gg[::-1], xi0


def main():
    out, png = sys.argv[1], sys.argv[2]
    gamma, E, rho0 = 5.0 / 3.0, 1.0, 1.0
    last = sorted(glob.glob(out + "/snapshot_*.h5"))[-1]
    with h5py.File(last, "r") as f:
        t = float(np.atleast_1d(f["Header"].attrs["Time"])[0])
        x = f["PartType0/Coordinates"][:] - 0.5
        rho = f["PartType0/Densities"][:]
    r = np.sqrt((x**2).sum(axis=1))
    xi, gg, xi0 = similarity(gamma)
    R = xi0 * (E * t**2 / rho0) ** 0.2
    rr = np.linspace(0, 0.5, 1001)
    exact = np.where(rr < R, rho0 * np.interp(rr / R, xi, gg), rho0)
    edges = np.linspace(0, 0.5, 41)
    idx = np.digitize(r, edges) - 1
    centres = 0.5 * (edges[1:] + edges[:-1])
    mean = np.array([rho[idx == k].mean() if np.any(idx == k) else np.nan for k in range(40)])
    r_peak = centres[np.nanargmax(mean)]
    plt.figure(figsize=(7, 4.5))
    plt.plot(r, rho, ".", ms=1.5, color="C0", alpha=0.4, label=f"SPH particles ({len(r)})")
    plt.plot(centres, mean, "o-", ms=3, color="C1", label="SPH shell mean")
    plt.plot(rr, exact, "k-", lw=1.2, label=f"similarity solution, xi0 = {xi0:.5f}")
    plt.axvline(R, color="k", ls=":", lw=0.8)
    plt.xlim(0, 0.6)
    plt.xlabel("r")
    plt.ylabel("density")
    plt.title(f"Sedov-Taylor 3D, t = {t:.3g}: R = {R:.4f}, peak of shell mean at {r_peak:.4f}")
    plt.legend()
    plt.tight_layout()
    plt.savefig(png, dpi=120)
    print(f"sedov: t = {t:.4g}, xi0 = {xi0:.5f}, R = {R:.4f}, peak of shell mean at {r_peak:.4f}")


if __name__ == "__main__":
    main()
