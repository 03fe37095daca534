"""The accuracy-cost ladder: runs every case at several resolutions and settings and appends one
row per (run, error measure) to OUT/runs.csv as soon as the run ends (a killed study keeps what
it finished). Called by ./run, which finds the programs; see ./run --help.

Cases and error measures (issue 8):
  sod1d     L1 density against the exact Riemann solution (Toro 2009) on x in [0.5, 1.5],
            weighted by particle volume m/rho, as samples/sod/plot.py.
  sod3d     the same along x: mean density in 50 x-bins against the mean exact density of the
            same particles, averaged over the bins.
  sedov3d   blast radius: the density-weighted mean radius of the particles above 1.5 rho0,
            sum rho_i r_i / sum rho_i (each particle stands for m/rho of volume, so this is
            int rho^2 r^3 dr / int rho^2 r^2 dr), scaled by R over the same statistic of the
            exact profile (as tests/validation/hydro_sedov.cpp), against R = xi0 (E t^2 /
            rho0)^(1/5): it uses every shocked particle, so it is not noisy in N; also the shock
            radius as the peak of the shell-mean density (100 shells on [0, 0.5], parabola
            through the top three), which depends on which shell the few densest particles
            fall in; energy: |E_tot(t_end) - E_tot(0)| / E_tot(0) from diagnostics.tsv.
  gravity   RMS relative acceleration error against direct summation per solver and setting
            (bench_gravity: uniform sphere and a 0.9 + 0.1 two-body set-up; the tree per
            opening angle, the fmm per order, opening angle, leaf cells and accuracy).
  planet    icgen body --relax (iron core 30%, granite mantle, Mars mass): RMS speed / v_esc
            after a fixed number of dynamical times, and the worst shell's density error
            against the hydrostatic profile (icgen's relax report).
  impact    giant impact (samples/giant-impact set-up) at two or three resolutions: largest
            bound remnant mass / total mass (analyze remnants) and its change from the finest.
Cost: wall_s is the wall time of the run's program (the machine's load is in report.md),
cpu_s its user + system CPU time (getrusage of the child), particle_steps = N x steps from
diagnostics.tsv, updates_per_s = particle_steps / wall_s.
"""
import argparse
import csv
import glob
import os
import re
import resource
import subprocess
import sys
import time

import h5py
import numpy as np

import exact

FIELDS = ["case", "particles", "kernel", "n_ngb", "cfl", "opening_angle", "time_bins", "error_name",
          "error_value", "wall_s", "cpu_s", "particle_steps", "updates_per_s", "status", "note"]

# kernel support H = gamma_K h (Dehnen & Aly 2012), libsph/sph/kernels/kernel_shapes.hpp
GAMMA_K = {("cubic_spline", 1): 3 ** 0.5, ("cubic_spline", 3): 30 ** 0.5 / 3,
           ("wendland_c2", 1): 1.6201851746019651, ("wendland_c2", 3): 15 ** 0.5 / 2}
UNIT_BALL = {1: 2.0, 3: 4.0 * np.pi / 3.0}


def eta_for(kernel, n_ngb, dim):
    """eta such that N_ngb = V_d (gamma_K eta)^d (docs/ARCHITECTURE.md)."""
    return (n_ngb / UNIT_BALL[dim]) ** (1.0 / dim) / GAMMA_K[(kernel, dim)]


class Study:
    def __init__(self, args):
        self.a = args
        self.out = args.out
        self.work = os.path.join(self.out, "runs")
        os.makedirs(self.work, exist_ok=True)
        self.csv = os.path.join(self.out, "runs.csv")
        with open(self.csv, "w", newline="") as f:
            csv.writer(f).writerow(FIELDS)
        self.notes = []
        self.samples = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                                    "samples")

    # --- plumbing -------------------------------------------------------------------------
    def row(self, **kw):
        r = {k: kw.get(k, "") for k in FIELDS}
        for k in ("error_value", "wall_s", "cpu_s", "updates_per_s"):
            if isinstance(r[k], float):
                r[k] = f"{r[k]:.6g}"
        with open(self.csv, "a", newline="") as f:
            csv.writer(f).writerow([r[k] for k in FIELDS])
        print(f"  {r['case']:8s} N={r['particles']:>7} {r['kernel']:12s} ngb={r['n_ngb']:>5} "
              f"cfl={r['cfl']:>4} theta={r['opening_angle']:>4} {r['error_name']}={r['error_value']}"
              f" wall={r['wall_s']}s {r['status']} {r['note']}", flush=True)

    def note(self, text):
        self.notes.append(text)
        with open(os.path.join(self.out, "notes.txt"), "a") as f:
            f.write(text + "\n")
        print("  note: " + text, flush=True)

    def call(self, cmd, log, timeout=None, stdout=None):
        """Run cmd; return (rc, wall_s, cpu_s, stderr text). stderr goes to log."""
        timeout = timeout or self.a.timeout
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.monotonic()
        with open(log, "w") as err:
            try:
                rc = subprocess.run(cmd, stdout=stdout or subprocess.DEVNULL, stderr=err,
                                    timeout=timeout).returncode
            except subprocess.TimeoutExpired:
                rc = "timeout"
        wall = time.monotonic() - t0
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
        with open(log) as f:
            text = f.read()
        return rc, wall, cpu, text

    @staticmethod
    def tail(text, n=1):
        lines = [l for l in text.strip().splitlines() if l.strip()]
        return " / ".join(lines[-n:])[:200] if lines else ""

    @staticmethod
    def diagnostics(run_dir):
        """diagnostics.tsv as a dict of numpy columns (header line names them)."""
        path = os.path.join(run_dir, "diagnostics.tsv")
        with open(path) as f:
            lines = [l for l in f if l.strip()]
        header = lines[0].lstrip("#").split()
        data = np.array([[float(v) for v in l.split()] for l in lines[1:] if not l.startswith("#")])
        return {k: data[:, i] for i, k in enumerate(header)}

    @staticmethod
    def last_snapshot(run_dir):
        snaps = sorted(glob.glob(os.path.join(run_dir, "snapshot_*.h5")))
        with h5py.File(snaps[-1], "r") as f:
            t = float(np.atleast_1d(f["Header"].attrs["Time"])[0])
            g = f["PartType0"]
            return t, g["Coordinates"][:], g["Densities"][:], g["Masses"][:]

    def sph(self, tag, scene, ic_args, sets, timeout=None):
        """icgen + sphrun; returns (run_dir, n, wall, cpu, particle_steps, error text or None)."""
        d = os.path.join(self.work, tag)
        os.makedirs(d, exist_ok=True)
        for old in glob.glob(os.path.join(d, "snapshot_*.h5")):
            os.remove(old)
        ic = os.path.join(d, "ic.h5")
        rc, _, _, text = self.call([self.a.icgen] + ic_args + ["-o", ic], os.path.join(d, "icgen.log"))
        if rc != 0:
            return d, 0, 0.0, 0.0, 0, "icgen failed: " + self.tail(text)
        with h5py.File(ic, "r") as f:
            n = int(f["PartType0/Masses"].shape[0])
        cmd = [self.a.sphrun, scene, "--ic", ic, "--out", d, "--quiet"]
        for s in sets:
            cmd += ["--set", s]
        rc, wall, cpu, text = self.call(cmd, os.path.join(d, "sphrun.log"), timeout)
        if rc != 0:
            return d, n, wall, cpu, 0, f"sphrun rc {rc}: " + self.tail(text)
        diag = self.diagnostics(d)
        steps = int(diag["step"][-1]) if "step" in diag else len(diag["time"]) - 1
        if "active" in diag:  # particle-updates: with time bins fewer than n per step
            return d, n, wall, cpu, int(np.sum(diag["active"][1:])), None
        return d, n, wall, cpu, n * steps, None

    @staticmethod
    def with_bins(ladder, bins):
        """The ladder's runs with one global step, then the `bins` entries with time bins."""
        return [(r, False) for r in ladder] + [(r, True) for r in bins]

    # --- cases ----------------------------------------------------------------------------
    def sod1d(self):
        scene = os.path.join(self.samples, "sod", "scene.toml")
        g = 1.4
        if self.a.quick:
            ladder = [(n, k, 4.28, 0.2) for n in (144, 288, 576) for k in ("cubic_spline", "wendland_c2")]
            ladder += [(288, "cubic_spline", 4.28, c) for c in (0.1, 0.4)]
            ladder += [(288, "cubic_spline", 6.0, 0.2)]
        else:
            ladder = [(n, k, ngb, 0.2) for n in (225, 450, 900, 1800, 3600, 7200)
                      for k in ("cubic_spline", "wendland_c2") for ngb in (4.28, 6.0)]
            ladder += [(900, k, 4.28, c) for k in ("cubic_spline", "wendland_c2") for c in (0.1, 0.3, 0.4)]
        # With time bins ([run] time_bins, issue 20): what they cost in accuracy, save in time.
        bins_ladder = [(288, "cubic_spline", 4.28, 0.2)] if self.a.quick else \
            [(n, "cubic_spline", 4.28, 0.2) for n in (900, 3600)]
        for (n, k, ngb, cfl), bins in self.with_bins(ladder, bins_ladder):
            eta = eta_for(k, ngb, 1)
            tag = f"sod1d_{n}_{k}_{ngb}_{cfl}" + ("_bins" if bins else "")
            d, n_real, wall, cpu, ps, err = self.sph(
                tag, scene, ["sod", "--dimension", "1", "--particles", str(n), "--gamma", str(g),
                             "--eta", f"{eta:.6g}"],
                [f"hydro.kernel={k}", f"hydro.eta={eta:.6g}", f"hydro.cfl={cfl}",
                 "run.snapshot_every=0.2", f"run.time_bins={'true' if bins else 'false'}"])
            base = dict(case="sod1d", particles=n_real or n, kernel=k, n_ngb=ngb, cfl=cfl,
                        time_bins="on" if bins else "off",
                        opening_angle="", error_name="L1_density", wall_s=wall, cpu_s=cpu,
                        particle_steps=ps, updates_per_s=ps / wall if wall > 0 else 0.0)
            if err:
                self.row(**base, status="failed", note=err)
                continue
            t, x, rho, m = self.last_snapshot(d)
            x = x[:, 0]
            w = (x > 0.5) & (x < 1.5)
            vol = m[w] / rho[w]
            ex = exact.sod_density(x[w], t, g)
            l1 = float(np.sum(vol * np.abs(rho[w] - ex)) / np.sum(vol))
            self.row(**base, error_value=l1, status="ok", note=f"t={t:.3g}")

    def sod3d(self):
        scene = os.path.join(self.samples, "sod", "scene3d.toml")
        g = 5.0 / 3.0
        # The support H must stay below half the 0.5 box width in the sparse (rarefied) half:
        # n >= 8 for the cubic spline (48 neighbours), n >= 10 for Wendland C2 (100).
        if self.a.quick:
            ladder = [(9 * 8 ** 3, "cubic_spline", 48.0, 0.2), (9 * 10 ** 3, "wendland_c2", 100.0, 0.2)]
        else:
            ladder = [(9 * c ** 3, "cubic_spline", 48.0, 0.2) for c in (8, 10, 12, 14, 16)]
            ladder += [(9 * c ** 3, "wendland_c2", 100.0, 0.2) for c in (10, 12, 14, 16)]
            ladder += [(9 * 10 ** 3, "wendland_c2", 60.0, 0.2), (9 * 10 ** 3, "wendland_c2", 150.0, 0.2)]
            ladder += [(9 * 10 ** 3, "wendland_c2", 100.0, c) for c in (0.1, 0.3)]
        bins_ladder = [(9 * 10 ** 3, "wendland_c2", 100.0, 0.2)] if self.a.quick else \
            [(9 * c ** 3, "wendland_c2", 100.0, 0.2) for c in (10, 16)]
        for (n, k, ngb, cfl), bins in self.with_bins(ladder, bins_ladder):
            eta = eta_for(k, ngb, 3)
            tag = f"sod3d_{n}_{k}_{ngb}_{cfl}" + ("_bins" if bins else "")
            d, n_real, wall, cpu, ps, err = self.sph(
                tag, scene, ["sod", "--dimension", "3", "--particles", str(n), "--gamma", f"{g:.17g}",
                             "--eta", f"{eta:.6g}"],
                [f"hydro.kernel={k}", f"hydro.eta={eta:.6g}", f"hydro.cfl={cfl}",
                 "run.snapshot_every=0.2", f"run.time_bins={'true' if bins else 'false'}"])
            base = dict(case="sod3d", particles=n_real or n, kernel=k, n_ngb=ngb, cfl=cfl,
                        time_bins="on" if bins else "off",
                        opening_angle="", error_name="L1_density_xbins", wall_s=wall, cpu_s=cpu,
                        particle_steps=ps, updates_per_s=ps / wall if wall > 0 else 0.0)
            if err:
                self.row(**base, status="failed", note=err)
                continue
            t, x, rho, _ = self.last_snapshot(d)
            x = x[:, 0]
            w = (x > 0.5) & (x < 1.5)
            ex = exact.sod_density(x[w], t, g)
            edges = np.linspace(0.5, 1.5, 51)
            idx = np.digitize(x[w], edges) - 1
            diffs = [abs(rho[w][idx == b].mean() - ex[idx == b].mean())
                     for b in range(50) if np.any(idx == b)]
            self.row(**base, error_value=float(np.mean(diffs)), status="ok", note=f"t={t:.3g}")

    def sedov3d(self):
        scene = os.path.join(self.samples, "sedov", "scene.toml")
        g = 5.0 / 3.0
        xi_exact, rho_exact, xi0 = exact.sedov_profile(g)
        # 12^3 is too coarse for Wendland C2 with 100 neighbours: the hot bubble's H passes half
        # the unit box (neighbour search refuses), so Wendland starts at 16^3.
        if self.a.quick:
            ladder = [(c ** 3, "cubic_spline", 48.0, 0.2) for c in (12, 16)]
            ladder += [(16 ** 3, "wendland_c2", 100.0, 0.2)]
        else:
            ladder = [(c ** 3, "cubic_spline", 48.0, 0.2) for c in (12, 16, 20, 24, 32)]
            ladder += [(c ** 3, "wendland_c2", 100.0, 0.2) for c in (16, 20, 24, 32)]
            ladder += [(20 ** 3, "cubic_spline", 48.0, c) for c in (0.1, 0.3)]
        bins_ladder = [(16 ** 3, "cubic_spline", 48.0, 0.2)] if self.a.quick else \
            [(c ** 3, "cubic_spline", 48.0, 0.2) for c in (20, 32)]
        for (n, k, ngb, cfl), bins in self.with_bins(ladder, bins_ladder):
            eta = eta_for(k, ngb, 3)
            tag = f"sedov3d_{n}_{k}_{ngb}_{cfl}" + ("_bins" if bins else "")
            d, n_real, wall, cpu, ps, err = self.sph(
                tag, scene, ["sedov", "--particles", str(n), "--eta", f"{eta:.6g}"],
                [f"hydro.kernel={k}", f"hydro.eta={eta:.6g}", f"hydro.cfl={cfl}",
                 "run.snapshot_every=0.1", f"run.time_bins={'true' if bins else 'false'}"])
            base = dict(case="sedov3d", particles=n_real or n, kernel=k, n_ngb=ngb, cfl=cfl,
                        time_bins="on" if bins else "off",
                        opening_angle="", wall_s=wall, cpu_s=cpu, particle_steps=ps,
                        updates_per_s=ps / wall if wall > 0 else 0.0)
            if err:
                self.row(**base, error_name="blast_radius_rel", status="failed", note=err)
                self.row(**base, error_name="shock_radius_rel", status="failed", note=err)
                continue
            t, x, rho, _ = self.last_snapshot(d)
            r = np.sqrt(((x - 0.5) ** 2).sum(axis=1))
            R = xi0 * t ** 0.4  # E = rho0 = 1
            shocked = rho > 1.5
            rr = (np.arange(20000) + 0.5) / 20000 * R
            de = np.interp(rr / R, xi_exact, rho_exact)
            keep = de > 1.5
            exact_mean = (de[keep] ** 2 * rr[keep] ** 3).sum() / (de[keep] ** 2 * rr[keep] ** 2).sum()
            if np.any(shocked):
                raw = (rho[shocked] * r[shocked]).sum() / rho[shocked].sum()
                radius = raw * R / exact_mean
                self.row(**base, error_name="blast_radius_rel", error_value=abs(radius - R) / R,
                         status="ok", note=f"t={t:.3g} R={R:.4f} radius={radius:.4f}")
            else:
                self.row(**base, error_name="blast_radius_rel", status="failed",
                         note="no particle above 1.5 rho0")
            edges = np.linspace(0.0, 0.5, 101)
            idx = np.digitize(r, edges) - 1
            centres = 0.5 * (edges[1:] + edges[:-1])
            mean = np.array([rho[idx == b].mean() if np.any(idx == b) else np.nan for b in range(100)])
            j = int(np.nanargmax(mean))
            r_peak = centres[j]
            if 0 < j < 99 and np.all(np.isfinite(mean[j - 1:j + 2])):
                y0, y1, y2 = mean[j - 1:j + 2]
                den = y0 - 2 * y1 + y2
                if den < 0:
                    r_peak += 0.5 * (y0 - y2) / den * (edges[1] - edges[0])
            self.row(**base, error_name="shock_radius_rel", error_value=abs(r_peak - R) / R,
                     status="ok", note=f"t={t:.3g} R={R:.4f} r_peak={r_peak:.4f}")
            diag = self.diagnostics(d)
            e = diag["E_tot"]
            self.row(**base, error_name="energy_rel", error_value=float(abs(e[-1] - e[0]) / abs(e[0])),
                     status="ok", note=f"E0={e[0]:.6g}")

    def gravity(self):
        if not (self.a.bench_gravity and os.access(self.a.bench_gravity, os.X_OK)):
            self.note("gravity: bench_gravity not found (build target bench_gravity); case skipped")
            return
        n = 100000 if self.a.quick else 1000000
        log = os.path.join(self.work, "bench_gravity.log")
        with open(os.path.join(self.work, "bench_gravity.txt"), "w") as out:
            rc, wall, cpu, text = self.call([self.a.bench_gravity, str(n)], log, stdout=out,
                                            timeout=max(self.a.timeout, 600))
        with open(os.path.join(self.work, "bench_gravity.txt")) as f:
            lines = f.read().splitlines()
        rows = 0
        for l in lines:
            parts = [p for p in l.replace("|", " ").split()]
            if len(parts) >= 14 and parts[0] in ("sphere", "two-body"):
                # set-up N solver theta RMS p99 direct mp tree walk total us/p cpu-us/p p/cs
                try:
                    setup, nn, solver = parts[0], int(parts[1]), parts[2]
                    theta, rms, p99 = float(parts[3]), float(parts[4]), float(parts[5])
                    total = float(parts[10])
                    cpu_us = float(parts[12])
                except ValueError:
                    continue
                self.row(case=f"gravity_{setup}", particles=nn,
                         kernel=f"wendland_c2 softening, {solver}", n_ngb=100, cfl="",
                         opening_angle=theta, error_name="rms_accel_rel",
                         error_value=rms, wall_s=total, cpu_s=cpu_us * 1e-6 * nn, particle_steps=nn,
                         updates_per_s=nn / total if total > 0 else 0.0, status="ok",
                         note=f"{solver}: p99 {p99:.2e}, {parts[6]} direct + {parts[7]} "
                              "multipole (fmm: cell-pair) interactions/particle")
                rows += 1
        if rows == 0:
            self.note(f"gravity: bench_gravity gave no rows (rc {rc}): {self.tail(text)}")

    BODY = ["--mass", "0.107", "--mass-unit", "earth", "--layer", "iron:0.3", "--layer", "granite"]

    def planet(self):
        ladder = [(500, 2.0), (1000, 2.0)] if self.a.quick else [(2000, 5.0), (5000, 5.0), (10000, 5.0)]
        for n, t_relax in ladder:
            d = os.path.join(self.work, f"planet_{n}_{t_relax}")
            os.makedirs(d, exist_ok=True)
            cmd = [self.a.icgen, "body"] + self.BODY + ["--particles", str(n), "--relax",
                                                        "--relax-time", str(t_relax), "--quiet",
                                                        "-o", os.path.join(d, "body.h5")]
            rc, wall, cpu, text = self.call(cmd, os.path.join(d, "icgen.log"))
            base = dict(case="planet", particles=n, kernel="wendland_c2", n_ngb=100, cfl=0.2,
                        opening_angle=0.5, wall_s=wall, cpu_s=cpu)
            if rc != 0:
                self.row(**base, error_name="rms_speed_over_vesc", status="failed",
                         note=f"icgen body --relax rc {rc}: " + self.tail(text))
                self.note(f"planet: icgen body --relax failed at N={n} ({self.tail(text)}); "
                          "case skipped")
                return
            ps = re.search(r"([0-9.eE+]+) particle-steps", text)
            rms = re.search(r"RMS speed / v_esc = ([0-9.eE+-]+)", text)
            worst = re.search(r"relaxed:.*?worst shell r = [0-9.eE+]+ km \(layer \d+\) ([+-][0-9.]+)%", text)
            within = re.search(r"relaxed:.*?within [0-9.]+% of the profile: \d+/\d+ \(([0-9.]+)%\)", text)
            ps = int(float(ps.group(1))) if ps else 0
            base.update(particle_steps=ps, updates_per_s=ps / wall if wall > 0 else 0.0)
            note = f"relax {t_relax} t_dyn"
            if within:
                note += f"; {within.group(1)}% of shells within 1% of the profile"
            if rms:
                self.row(**base, error_name="rms_speed_over_vesc", error_value=float(rms.group(1)),
                         status="ok", note=note)
            if worst:
                self.row(**base, error_name="density_worst_shell_rel",
                         error_value=abs(float(worst.group(1))) / 100.0, status="ok", note=note)
            if not (rms or worst):
                self.row(**base, error_name="rms_speed_over_vesc", status="failed",
                         note="no relax report in stderr: " + self.tail(text))

    def impact(self):
        if not os.access(self.a.analyze, os.X_OK):
            self.note(f"impact: {self.a.analyze} not found (build target analyze); case skipped")
            return
        ladder = [250, 500] if self.a.quick else [1000, 2000, 4000]
        t_relax, t_end = (1.0, 14400.0) if self.a.quick else (5.0, 14400.0)
        scene = os.path.join(self.samples, "giant-impact", "scene.toml")
        results = []
        for n in ladder:
            d = os.path.join(self.work, f"impact_{n}")
            os.makedirs(d, exist_ok=True)
            for old in glob.glob(os.path.join(d, "snapshot_*.h5")):
                os.remove(old)
            body = [self.a.icgen, "body"] + self.BODY + ["--particles", str(n), "--relax",
                                                         "--relax-time", str(t_relax), "--quiet"]
            t0 = time.monotonic()
            ok = True
            msg = ""
            for seed, name in ((1, "target"), (2, "impactor")):
                rc, _, _, text = self.call(body + ["--seed", str(seed), "-o", os.path.join(d, name + ".h5")],
                                           os.path.join(d, name + ".log"))
                if rc != 0:
                    ok, msg = False, f"icgen body rc {rc}: " + self.tail(text)
                    break
            if ok:
                rc, _, _, text = self.call(
                    [self.a.icgen, "impact", "--target", os.path.join(d, "target.h5"), "--impactor",
                     os.path.join(d, "impactor.h5"), "--speed", "1.2", "--speed-unit", "vesc",
                     "--angle", "45", "-o", os.path.join(d, "ic.h5")], os.path.join(d, "impact.log"))
                if rc != 0:
                    ok, msg = False, f"icgen impact rc {rc}: " + self.tail(text)
            setup_wall = time.monotonic() - t0
            base = dict(case="impact", particles=2 * n, kernel="wendland_c2", n_ngb=100, cfl=0.2,
                        opening_angle=0.5)
            if not ok:
                self.row(**base, error_name="largest_remnant_fraction", status="failed", note=msg)
                self.note(f"impact: set-up failed at {n} per body ({msg}); case skipped")
                return
            rc, wall, cpu, text = self.call(
                [self.a.sphrun, scene, "--ic", os.path.join(d, "ic.h5"), "--out", d, "--quiet",
                 "--set", f"run.t_end={t_end}", "--set", f"run.snapshot_every={t_end}",
                 "--set", "run.checkpoint_every=0"],
                os.path.join(d, "sphrun.log"))
            if rc != 0:
                self.row(**base, error_name="largest_remnant_fraction", wall_s=wall, cpu_s=cpu,
                         status="failed", note=f"sphrun rc {rc}: " + self.tail(text))
                self.note(f"impact: sphrun failed at {n} per body ({self.tail(text)}); case stopped")
                return
            diag = self.diagnostics(d)
            ps = 2 * n * int(diag["step"][-1])
            last = sorted(glob.glob(os.path.join(d, "snapshot_*.h5")))[-1]
            rem_log = os.path.join(d, "remnants.log")
            with open(os.path.join(d, "remnants.tsv"), "w") as out:
                rc, _, _, text = self.call([self.a.analyze, "remnants", last], rem_log, stdout=out)
            frac = self.largest_remnant(os.path.join(d, "remnants.tsv"), last)
            if rc != 0 or frac is None:
                self.row(**base, error_name="largest_remnant_fraction", wall_s=wall, cpu_s=cpu,
                         particle_steps=ps, status="failed", note="analyze remnants: " + self.tail(text))
                return
            results.append((n, frac, base, wall, cpu, ps, setup_wall))
        finest = results[-1][1]
        for n, frac, base, wall, cpu, ps, setup_wall in results:
            common = dict(base, wall_s=wall, cpu_s=cpu, particle_steps=ps,
                          updates_per_s=ps / wall if wall > 0 else 0.0)
            note = f"set-up (2 relaxed bodies + impact) {setup_wall:.1f} s not in wall_s"
            self.row(**common, error_name="largest_remnant_fraction", error_value=frac, status="ok",
                     note=note)
            if n != results[-1][0]:
                self.row(**common, error_name="largest_remnant_change_vs_finest",
                         error_value=abs(frac - finest) / finest, status="ok",
                         note=f"finest = {2 * results[-1][0]} particles")

    @staticmethod
    def largest_remnant(tsv, snapshot):
        """Largest bound remnant's mass over the total mass, from analyze remnants' table."""
        with h5py.File(snapshot, "r") as f:
            total = float(f["PartType0/Masses"][:].sum())
        with open(tsv) as f:
            lines = [l.rstrip("\n") for l in f if l.strip()]
        header = None
        masses = []
        for l in lines:
            if l.startswith("#"):
                continue
            cols = l.split("\t") if "\t" in l else l.split()
            if header is None and any(c.lower().startswith("mass") or c.lower() == "m" for c in cols):
                header = [c.lower() for c in cols]
                continue
            if header:
                k = next(i for i, c in enumerate(header) if c.startswith("mass") or c == "m")
                try:
                    masses.append(float(cols[k]))
                except (ValueError, IndexError):
                    pass
        return max(masses) / total if masses else None


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--quick", action="store_true")
    p.add_argument("--out", required=True)
    p.add_argument("--icgen", required=True)
    p.add_argument("--sphrun", required=True)
    p.add_argument("--analyze", required=True)
    p.add_argument("--bench-gravity", default="")
    p.add_argument("--cases", default="sod1d,sod3d,sedov3d,gravity,planet,impact")
    p.add_argument("--timeout", type=float, default=0.0, help="per run, s (default 300 quick, 1800 full)")
    a = p.parse_args()
    a.timeout = a.timeout or (300.0 if a.quick else 1800.0)
    s = Study(a)
    for case in a.cases.split(","):
        t0 = time.monotonic()
        print(f"accuracy-cost: {case}", flush=True)
        try:
            getattr(s, case)()
        except Exception as e:  # one broken case must not lose the others
            s.note(f"{case}: stopped by {type(e).__name__}: {e}")
        print(f"accuracy-cost: {case} done in {time.monotonic() - t0:.1f} s", flush=True)
        with open(os.path.join(a.out, "case_times.txt"), "a") as f:
            f.write(f"{case}\t{time.monotonic() - t0:.1f}\n")


if __name__ == "__main__":
    sys.exit(main())
