#!/usr/bin/env python3
"""Linear stability of Monaghan's (2000) artificial stress on the 2D square lattice (issue 21).

A lattice (spacing 1) under uniform tension P0 < 0, Wendland C2 (H = gamma eta), bulk modulus
K = 1000 |P0| (basalt at P0 = -27 MPa). For a Bloch wave xi exp(i k.x) the SPH momentum
equation with the artificial stress f^n (R_i + R_j) grad W, R = eps P/rho^2 in tension, gives
omega^2 xi = (K/|P0|) s_eff (s . xi) - 2 M(k) xi   (units |P0| m / rho^2), with
  s     = sum_j W'(r_j) rhat_j sin(k.r_j)               (the density's response),
  s_eff = sum_j (1 - eps f^n w(k)) W'(r_j) rhat_j sin(k.r_j)   (the pressure force's),
  M     = sum_j J(r_j) (1 - cos k.r_j),  J the Jacobian of (1 - eps f^n) W'(r) rhat,
w(k) = 1 for R from the particle's own stress (today), or the kernel's transform for R from a
kernel-smoothed stress. omega^2 < 0 grows. Prints the most unstable mode for each case.
Measured in sphrun (README): eps 0.1 slows the box's instability, 0.3 speeds it up at eta 1.5.
"""
import numpy as np

GAMMA = 3 * np.sqrt(10) / 5  # Wendland C2, 2D: H/h


def W(q):
    return (1 - q) ** 4 * (1 + 4 * q) if q < 1 else 0.0


def dW(q):
    return -20 * q * (1 - q) ** 3 if q < 1 else 0.0


def d2W(q):
    return -20 * (1 - q) ** 3 + 60 * q * (1 - q) ** 2 if q < 1 else 0.0


def neighbours(eta):
    H = GAMMA * eta
    R = int(np.ceil(H)) + 1
    return H, [(i, j) for i in range(-R, R + 1) for j in range(-R, R + 1)
               if (i, j) != (0, 0) and np.hypot(i, j) < H]


def smoothing(eta, k):
    H, nb = neighbours(eta)
    num = 1.0 + sum(W(np.hypot(i, j) / H) * np.cos(k @ (i, j)) for i, j in nb)
    return num / (1.0 + sum(W(np.hypot(i, j) / H) for i, j in nb))


def omega2(eta, eps, k, n=4, k_ratio=1000.0, smoothed=False):
    H, nb = neighbours(eta)
    w_dp = W(1 / H)
    wk = smoothing(eta, k) if smoothed else 1.0
    M = np.zeros((2, 2))
    s = np.zeros(2)
    se = np.zeros(2)
    for i, j in nb:
        r = np.hypot(i, j)
        q, rh = r / H, np.array([i, j]) / r
        f, fp = W(q) / w_dp, dW(q) / H / w_dp
        Wp, Wpp = dW(q) / H, d2W(q) / H ** 2
        g = (1 - eps * f ** n) * Wp
        gp = Wpp * (1 - eps * f ** n) - eps * n * f ** (n - 1) * fp * Wp
        J = gp * np.outer(rh, rh) + (g / r) * (np.eye(2) - np.outer(rh, rh))
        phase = k @ (i, j)
        M += J * (1 - np.cos(phase))
        s += Wp * rh * np.sin(phase)
        se += (1 - eps * f ** n * wk) * Wp * rh * np.sin(phase)
    return np.linalg.eigvals(k_ratio * np.outer(se, s) - 2 * M).real.min()


def worst(eta, eps, smoothed):
    best = (np.inf, None)
    for kx in np.linspace(0.3 * np.pi, np.pi, 141):
        for ky in (0.0, 0.5 * kx, kx):
            w = omega2(eta, eps, np.array([kx, ky]), smoothed=smoothed)
            if w < best[0]:
                best = (w, (kx / np.pi, ky / np.pi))
    return best


if __name__ == "__main__":
    for smoothed in (False, True):
        print("R from the", "kernel-smoothed stress" if smoothed else "particle's own stress")
        for eta in (1.2, 1.5):
            for eps in (0.0, 0.1, 0.15, 0.3):
                w, k = worst(eta, eps, smoothed)
                print(f"  eta {eta} eps {eps:4}: min omega^2 {w:+8.3f} at k = ({k[0]:.2f}, "
                      f"{k[1]:.2f}) pi")
