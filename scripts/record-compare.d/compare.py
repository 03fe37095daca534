#!/usr/bin/env python3
"""Compare two records of scripts/record-compare.sh (usage there)."""
import argparse
import math
import pathlib
import sys

import h5py
import numpy as np

# Columns and lines that carry wall-clock figures: they differ between any two runs.
TIMING_COLUMNS = {"wall", "wall_s", "updates_per_s", "updates/s"}
TIMING_PREFIXES = ("t_", "seconds", "wall")


def timing_column(name):
    return name in TIMING_COLUMNS or name.startswith(TIMING_PREFIXES) or name.endswith("_s")


def datasets(f):
    out = {}
    f.visititems(lambda k, o: out.__setitem__(k, o) if isinstance(o, h5py.Dataset) else None)
    return out


def attributes(f):
    out = {}

    def visit(name, obj):
        for k, v in obj.attrs.items():
            out[f"{name}@{k}"] = v
    visit("/", f)
    f.visititems(visit)
    return out


def rel_diff(a, b):
    """Largest |a - b| / max|a| of two arrays; 0 if equal bit for bit, inf if shapes differ."""
    a, b = np.asarray(a), np.asarray(b)
    if a.shape != b.shape or a.dtype.kind != b.dtype.kind:
        return math.inf
    if a.dtype.kind not in "fiu":
        return 0.0 if np.array_equal(a, b) else math.inf
    if np.array_equal(a, b, equal_nan=a.dtype.kind == "f"):
        return 0.0
    a = a.astype(np.float64)
    b = b.astype(np.float64)
    scale = np.max(np.abs(a)) if a.size else 0.0
    d = np.max(np.abs(a - b))
    return d / scale if scale > 0 else math.inf


def compare_h5(ref, new, skip_parameters=False):
    worst, where = 0.0, ""
    with h5py.File(ref, "r") as fa, h5py.File(new, "r") as fb:
        da, db = datasets(fa), datasets(fb)
        if set(da) != set(db):
            return math.inf, f"datasets differ: {sorted(set(da) ^ set(db))}"
        for k in sorted(da):
            d = rel_diff(da[k][()], db[k][()])
            if d > worst:
                worst, where = d, k
        aa, ab = attributes(fa), attributes(fb)
        for k in sorted(set(aa) | set(ab)):
            if "Parameters" in k and ("run:scene_file" in k or skip_parameters):
                continue  # the record's own path; the text record of the scene if asked
            if k not in aa:
                continue  # added by the newer build (a new run-state entry): not a result
            if k not in ab:
                return math.inf, f"attribute {k} only in one"
            d = rel_diff(aa[k], ab[k])
            if d > worst:
                worst, where = d, "attribute " + k
    return worst, where


def table_rows(path):
    lines = path.read_text().splitlines()
    if not lines:
        return [], []
    head = lines[0].split("\t")
    keep = [i for i, h in enumerate(head) if not timing_column(h.strip().lower())]
    rows = [[r.split("\t")[i] if i < len(r.split("\t")) else "" for i in keep]
            for r in lines[1:]]
    return [head[i] for i in keep], rows


def compare_table(ref, new):
    ha, ra = table_rows(ref)
    hb, rb = table_rows(new)
    # A column that only the newer table has (a column added at its end) is not a result
    # change; the columns both have are compared. A column dropped is.
    if any(h not in hb for h in ha) or len(ra) != len(rb):
        return math.inf, f"header or row count differs ({len(ra)} vs {len(rb)} rows)"
    pick = [hb.index(h) for h in ha]
    rb = [[r[i] if i < len(r) else "" for i in pick] for r in rb]
    # A column's differences are judged against its largest value (as a dataset's), so that
    # a sum that should be zero (momentum, angular momentum) is not judged by its round-off.
    scale = {}
    for x in ra:
        for h, p in zip(ha, x):
            try:
                scale[h] = max(scale.get(h, 0.0), abs(float(p)))
            except ValueError:
                pass
    worst, where = 0.0, ""
    for n, (x, y) in enumerate(zip(ra, rb)):
        for h, p, q in zip(ha, x, y):
            if p == q:
                continue
            try:
                a, b = float(p), float(q)
                d = abs(a - b) / max(scale.get(h, 0.0), 1e-300)
            except ValueError:
                d = math.inf
            if d > worst:
                worst, where = d, f"row {n + 1} column {h}"
    return worst, where


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("reference")
    ap.add_argument("record")
    ap.add_argument("--rtol", type=float, default=0.0)
    ap.add_argument("--skip-parameters", action="store_true",
                    help="leave out /Parameters (the scene's text record) from the comparison")
    a = ap.parse_args()
    ref, new = pathlib.Path(a.reference), pathlib.Path(a.record)
    failed = 0
    for case in sorted(p for p in ref.iterdir() if p.is_dir()):
        files = sorted(p.relative_to(case) for p in case.rglob("*")
                       if p.is_file() and p.suffix in (".h5", ".tsv"))
        if not (new / case.name).is_dir():
            print(f"{case.name}: missing in {new}")
            failed += 1
            continue
        worst_case = 0.0
        for rel in files:
            other = new / case.name / rel
            if not other.exists():
                print(f"{case.name}/{rel}: missing")
                failed += 1
                continue
            if rel.suffix == ".h5":
                d, where = compare_h5(case / rel, other, a.skip_parameters)
            else:
                d, where = compare_table(case / rel, other)
            worst_case = max(worst_case, d)
            if d > 0:
                print(f"{case.name}/{rel}: max relative difference {d:.3e} ({where})")
            if d > a.rtol:
                failed += 1
        verdict = "identical" if worst_case == 0 else f"max relative difference {worst_case:.3e}"
        print(f"== {case.name}: {len(files)} files, {verdict}")
    print("record-compare: " + ("OK" if failed == 0 else f"{failed} files differ beyond "
                                f"rtol {a.rtol:g}"))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
