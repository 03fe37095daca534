"""Exact solutions for the accuracy-cost study, copied from samples/sod/plot.py and
samples/sedov/plot.py (so this folder runs on its own):

- Sod: exact Riemann solver after Toro (2009), "Riemann Solvers and Numerical Methods for
  Fluid Dynamics", ch. 4 (pressure function eq. 4.6-4.7, Newton iteration for p*, wave
  sampling sec. 4.5).
- Sedov-Taylor: similarity solution integrated inward from the strong-shock jump (RK4) in
  u = R' f(xi), rho = rho0 g(xi), p = rho0 R'^2 h(xi), xi = r/R (Sedov 1959; Landau &
  Lifshitz sec. 106); xi0 from the energy integral (1.15167 for gamma 5/3).
"""
import numpy as np


def _pressure_function(p, rho, pk, g):
    c = np.sqrt(g * pk / rho)
    if p > pk:  # shock
        a, b = 2.0 / ((g + 1) * rho), (g - 1) / (g + 1) * pk
        f = (p - pk) * np.sqrt(a / (p + b))
        df = np.sqrt(a / (b + p)) * (1 - 0.5 * (p - pk) / (b + p))
    else:  # rarefaction
        f = 2 * c / (g - 1) * ((p / pk) ** ((g - 1) / (2 * g)) - 1)
        df = (p / pk) ** (-(g + 1) / (2 * g)) / (rho * c)
    return f, df


def riemann_star(left, right, g):
    (rl, ul, pl), (rr, ur, pr) = left, right
    p = 0.5 * (pl + pr)
    for _ in range(100):
        fl, dfl = _pressure_function(p, rl, pl, g)
        fr, dfr = _pressure_function(p, rr, pr, g)
        dp = (fl + fr + ur - ul) / (dfl + dfr)
        p = max(p - dp, 1e-12)
        if abs(dp) < 1e-14 * p:
            break
    fl, _ = _pressure_function(p, rl, pl, g)
    fr, _ = _pressure_function(p, rr, pr, g)
    return p, 0.5 * (ul + ur) + 0.5 * (fr - fl)


def riemann_density(s, left, right, g, ps, us):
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


def sod_density(x, t, g, x0=1.0, left=(1.0, 0.0, 1.0), right=(0.125, 0.0, 0.1)):
    """Exact Sod density at positions x (array) and time t, interface at x0."""
    ps, us = riemann_star(left, right, g)
    return np.array([riemann_density((xx - x0) / t, left, right, g, ps, us) for xx in x])


def _sedov_rhs(xi, y, g):
    f, gg, h = y
    w = f - xi
    df = (1.5 * f - h / (gg * w) * (3 - 2 * g * f / xi)) / (w - g * h / (gg * w))
    dg = (-2 * gg * f / xi - gg * df) / w
    dh = h * (3 / w + g * dg / gg)
    return np.array([df, dg, dh])


def sedov_xi0(g, n=20000, xi_min=1e-3):
    """xi0 of R = xi0 (E t^2 / rho0)^(1/5) for a 3D blast with adiabatic index g."""
    xi = np.linspace(1.0, xi_min, n)
    y = np.array([2 / (g + 1), (g + 1) / (g - 1), 2 / (g + 1)])
    out = [y]
    for k in range(n - 1):
        a, d = xi[k], xi[k + 1] - xi[k]
        k1 = _sedov_rhs(a, y, g)
        k2 = _sedov_rhs(a + d / 2, y + d / 2 * k1, g)
        k3 = _sedov_rhs(a + d / 2, y + d / 2 * k2, g)
        k4 = _sedov_rhs(a + d, y + d * k3, g)
        y = y + d / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        out.append(y)
    out = np.array(out)
    f, gg, h = out[:, 0], out[:, 1], out[:, 2]
    integrand = (0.5 * gg * f**2 + h / (g - 1)) * xi**2
    trapz = getattr(np, "trapezoid", None) or np.trapz
    integral = -trapz(integrand, xi)  # xi decreasing
    return (25 / (16 * np.pi * integral)) ** 0.2
