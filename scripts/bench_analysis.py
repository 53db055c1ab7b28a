#!/usr/bin/env python3
"""The epsilon-quality comparison of benches/analysis.rs: on the same grasps (written by the
bench to target/graspforce-bench/analysis_grasps.json), the Ferrari-Canny L1 epsilon as
open-source planners compute it (scipy.spatial.ConvexHull of the contacts' edge wrenches, the
smallest facet offset), timed per grasp; then the ratio to graspforce's criterion estimates
(analysis/epsilon_l1/n), and force closure and max_wrench over one solve (also on the exact
cone, analysis_cone and analysis_elliptic), into benches/ANALYSIS.md. Needs numpy and scipy (scripts/bench installs them into a virtual
environment)."""

import json
import math
import statistics
import sys
import time
from pathlib import Path

import numpy as np
from scipy.spatial import ConvexHull

ROOT = Path(__file__).resolve().parents[1]
GRASPS = ROOT / "target/graspforce-bench/analysis_grasps.json"


def edge_wrenches(grasp):
    """Every contact's outer-pyramid edge wrenches [e; p x e / torque_scale]."""
    m = grasp["faces"]
    rows = []
    for c in grasp["contacts"]:
        p, n, t1, t2 = (np.array(c[k]) for k in ("p", "n", "t1", "t2"))
        r = c["mu"] / math.cos(math.pi / m)
        for j in range(m):
            phi = (2 * j + 1) * math.pi / m
            e = n + r * (math.cos(phi) * t1 + math.sin(phi) * t2)
            rows.append(np.concatenate([e, np.cross(p, e) / grasp["torque_scale"]]))
    return np.array(rows)


def scipy_epsilon(grasp):
    hull = ConvexHull(edge_wrenches(grasp))
    return float(np.min(-hull.equations[:, -1]))


def time_per_call(f, repeats=20):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def criterion_ns(name, group="analysis"):
    path = ROOT / "target/criterion" / group / name / "new" / "estimates.json"
    return json.loads(path.read_text())["median"]["point_estimate"]


def main():
    grasps = json.loads(GRASPS.read_text())
    lines = [
        "# Grasp analysis benchmarks",
        "",
        "Written by `scripts/bench_analysis.py` after `cargo bench --bench analysis` (one run,",
        "same machine; ratios within the run are the figures to compare, docs/performance.md).",
        "Outer pyramid, m = 8, 32 seeded force-closure grasps per contact count.",
        "",
        "| contacts | epsilon L1 (graspforce) | scipy ConvexHull epsilon | ratio | force closure / solve | max_wrench / solve |",
        "|---|---|---|---|---|---|",
    ]
    for n in sorted({g["n"] for g in grasps}):
        own = [g for g in grasps if g["n"] == n]
        scipy_ns = statistics.median(time_per_call(lambda g=g: scipy_epsilon(g)) for g in own) * 1e9
        eps = criterion_ns(f"epsilon_l1_{n}")
        solve = criterion_ns(f"solve_{n}")
        closure = criterion_ns(f"force_closure_{n}")
        wrench = criterion_ns(f"max_wrench_{n}")
        lines.append(
            f"| {n} | {eps / 1e3:.1f} us | {scipy_ns / 1e3:.0f} us | {scipy_ns / eps:.0f}x | "
            f"{closure / solve:.1f}x ({closure / 1e3:.1f} / {solve / 1e3:.1f} us) | {wrench / solve:.1f}x |"
        )
    lines += [
        "",
        "The same grasps on the exact cone, hard contacts and elliptic soft fingers (torsion 0.05 of",
        "the object's size), normal forces at most 3 (the wrench's own forces take 1), against one",
        "cold solve of the grasp:",
        "",
        "| contacts | model | solve | force closure / solve | max_wrench / solve |",
        "|---|---|---|---|---|",
    ]
    for model in ("cone", "elliptic"):
        group = f"analysis_{model}"
        for n in sorted({g["n"] for g in grasps}):
            solve = criterion_ns(f"solve_{n}", group)
            closure = criterion_ns(f"force_closure_{n}", group)
            wrench = criterion_ns(f"max_wrench_{n}", group)
            lines.append(
                f"| {n} | {model} | {solve / 1e3:.2f} us | {closure / solve:.1f}x ({closure / 1e3:.1f} us) | "
                f"{wrench / solve:.1f}x ({wrench / 1e3:.1f} us) |"
            )
    (ROOT / "benches/ANALYSIS.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    sys.exit(main())
