#!/usr/bin/env python3
"""DAQP, the dual active-set QP solver (PyPI `daqp`), on the report's Examples 1 and 2 beside
graspforce: run by scripts/bench after the criterion benches, in its virtual environment (numpy,
daqp, and graspforce's package installed from ./python).

DAQP is given the reduced problem of docs/design.md §1, built here with numpy from the report's
grasp matrix (docs/design.md §2), independently of the library and untimed: `f_p = -G^+ w` and
an orthonormal null-space basis `N` from numpy's SVD, the outer pyramid's rows `A` (m = 12, the
library's default, mu = 0.3), `R = A N`, `b = A f_p`; then minimise `||h||^2` (`H = 2I`, `f = 0`)
subject to `R h <= -b`. Each call is `daqp.solve` (a new workspace: cold). DAQP's figure is its
own solve phase, the `solve_time` of the call's info (measured inside DAQP's C code around the
active-set iterations and the recovery of the QP solution; its setup, the LDP transformation and
the workspace, is `setup_time`); the whole `daqp.solve` call (setup, solve and the Python binding)
is timed with `time.perf_counter_ns` too. DAQP's optimum must equal the exact optima of
docs/design.md §2 and graspforce's (its forces too) to 1e-8, or the script exits 1.

In the same process, graspforce through its Python package: the report's grasp matrix, default
options (outer pyramid, m = 12, exact), each timed call `reset_warm_start` + `set_wrench` +
`solve`, with `time.perf_counter_ns`. The two are timed in alternating rounds, so the machine's
drift hits them alike; the figures are medians over every call.

Writes target/graspforce-bench/daqp.json, which scripts/bench_results.py puts beside
graspforce's criterion medians (`report_ex{1,2}/gf_exact`) in benches/RESULTS.md.

Usage: target/bench-venv/bin/python scripts/bench_daqp.py
"""

import importlib.metadata
import json
import math
import os
import statistics
import sys
import time

import daqp
import graspforce as gf
import numpy as np
from graspforce.figures import PAPER_FRICTION, PAPER_GRASP_MATRIX

from bench_results import SIDE, load_medians

# The report's grasp matrix with its exact entries (docs/design.md §2), as graspforce's package
# defines it: 6 x 3n, the columns of contact i at 3i .. 3i+2 as (normal, t1, t2).
GRASP = PAPER_GRASP_MATRIX
MU = PAPER_FRICTION
FACES = 12
# case, wrench, the exact optimum ||f|| of the outer pyramid with m = 12 (docs/design.md §2)
EXAMPLES = [
    ("ex1", [0.0, 0.0, -1.0, 0.0, 0.0, 0.0], 2.4872326232),
    ("ex2", [1.0, -2.0, 5.0, -4.0, 1.0, 2.0], 12.5732000947),
]
# The optima of docs/design.md §2 have 10 decimals; DAQP's must match them and graspforce's.
TOLERANCE = 1e-8
ROUNDS = 25
CALLS_PER_ROUND = 400


def reduction(g, wrench):
    """`f_p = -G^+ w` and an orthonormal basis `N` of the null space of `G` (docs/design.md §1)."""
    u, s, vt = np.linalg.svd(g)
    rank = int(np.sum(s > s[0] * max(g.shape) * np.finfo(float).eps))
    if rank < g.shape[0] and np.linalg.norm(u[:, rank:].T @ wrench) > 1e-12 * np.linalg.norm(wrench):
        sys.exit("bench_daqp.py: the wrench has a component outside range(G)")
    fp = -vt[:rank].T @ ((u[:, :rank].T @ wrench) / s[:rank])
    return fp, vt[rank:].T


def pyramid_rows(num_contacts, mu, faces):
    """The outer pyramid's rows `cos(theta_k) ft1 + sin(theta_k) ft2 - mu fn <= 0`,
    `theta_k = 2 pi k / m`, one block of m rows per contact (docs/design.md §1)."""
    a = np.zeros((num_contacts * faces, 3 * num_contacts))
    for i in range(num_contacts):
        for k in range(faces):
            theta = 2 * math.pi * k / faces
            a[i * faces + k, 3 * i : 3 * i + 3] = [-mu, math.cos(theta), math.sin(theta)]
    return a


class Reduced:
    """The reduced problem `min ||h||^2 s.t. R h + b <= 0` of one wrench, as DAQP takes it."""

    def __init__(self, wrench):
        self.fp, self.basis = reduction(GRASP, np.asarray(wrench))
        a = pyramid_rows(GRASP.shape[1] // 3, MU, FACES)
        self.r = np.ascontiguousarray(a @ self.basis)
        self.upper = -(a @ self.fp)
        d = self.basis.shape[1]
        self.hessian = 2.0 * np.eye(d)
        self.linear = np.zeros(d)

    def solve(self):
        """One cold `daqp.solve`: (h, exit flag, info)."""
        h, _, flag, info = daqp.solve(self.hessian, self.linear, self.r, self.upper)
        return h, flag, info

    def forces(self, h):
        """The contact forces `f_p + N h` of a solution `h`."""
        return self.fp + self.basis @ h


def check(case, reduced, optimum, solver):
    """DAQP's optimum against docs/design.md §2 and graspforce's solve of the same wrench."""
    h, flag, info = reduced.solve()
    if flag != 1:
        sys.exit(f"bench_daqp.py: {case}: DAQP exit flag {flag}, not 1 (optimal)")
    forces = reduced.forces(h)
    norm = float(np.linalg.norm(forces))
    report = solver.solve()
    if report.status != gf.Status.OK:
        sys.exit(f"bench_daqp.py: {case}: graspforce status {report.status!r}")
    gf_forces = solver.forces()
    out = {
        "case": case,
        "faces": FACES,
        "constraints": int(reduced.r.shape[0]),
        "variables": int(reduced.r.shape[1]),
        "daqp_iterations": int(info["iterations"]),
        "force_norm": norm,
        "optimum": optimum,
        "gf_force_norm": report.force_norm,
        "gf_iterations": int(report.iterations),
        "norm_diff_optimum": norm - optimum,
        "norm_diff_graspforce": norm - report.force_norm,
        "forces_max_diff": float(np.max(np.abs(forces - gf_forces))),
    }
    worst = max(abs(out["norm_diff_optimum"]), abs(out["norm_diff_graspforce"]), out["forces_max_diff"])
    if worst > TOLERANCE:
        sys.exit(f"bench_daqp.py: {case}: DAQP's optimum differs by {worst:.1e} (> {TOLERANCE}): {out}")
    return out


def time_daqp(reduced, samples):
    """`CALLS_PER_ROUND` cold DAQP solves: appends (solve_time, setup_time, call) in ns."""
    for _ in range(CALLS_PER_ROUND):
        t0 = time.perf_counter_ns()
        _, flag, info = reduced.solve()
        t1 = time.perf_counter_ns()
        if flag != 1:
            sys.exit(f"bench_daqp.py: DAQP exit flag {flag} while timed")
        samples.append((info["solve_time"] * 1e9, info["setup_time"] * 1e9, t1 - t0))


def time_graspforce(solver, wrench, samples):
    """`CALLS_PER_ROUND` cold graspforce solves through the Python package: appends ns."""
    for _ in range(CALLS_PER_ROUND):
        t0 = time.perf_counter_ns()
        solver.reset_warm_start()
        solver.set_wrench(wrench)
        solver.solve()
        samples.append(time.perf_counter_ns() - t0)


class Case:
    """One example: its check, its reduced problem for DAQP, graspforce's solver, the samples."""

    def __init__(self, case, wrench, optimum):
        self.wrench = np.array(wrench)
        self.solver = gf.Solver.from_grasp_matrix(GRASP, [MU] * 3)
        self.solver.set_wrench(self.wrench)
        self.reduced = Reduced(self.wrench)
        self.record = check(case, self.reduced, optimum, self.solver)
        self.daqp_samples, self.gf_samples = [], []

    def time_round(self):
        time_daqp(self.reduced, self.daqp_samples)
        time_graspforce(self.solver, self.wrench, self.gf_samples)

    def summary(self):
        """The check's record with the medians (ns) and the conditions of the run."""
        solve_ns, setup_ns, call_ns = (statistics.median(s[k] for s in self.daqp_samples) for k in range(3))
        return dict(
            self.record,
            daqp_version=importlib.metadata.version("daqp"),
            graspforce_version=gf.__version__,
            calls=len(self.gf_samples),
            daqp_solve_ns=solve_ns,
            daqp_setup_ns=setup_ns,
            daqp_call_ns=call_ns,
            gf_python_ns=statistics.median(self.gf_samples),
            timed_at=time.time(),
            load_average=os.getloadavg()[0],
        )


def main():
    if gf.options().pyramid_faces != FACES:
        sys.exit(f"bench_daqp.py: the library's default is no longer m = {FACES} faces")
    cases = [Case(*example) for example in EXAMPLES]
    for _ in range(ROUNDS):
        for case in cases:
            case.time_round()
    medians = load_medians()
    records = [case.summary() for case in cases]
    if all(r["daqp_solve_ns"] == 0 for r in records):
        sys.exit("bench_daqp.py: DAQP reports no solve time (built without its PROFILING timer)")
    for r in records:
        criterion = medians.get(f"report_{r['case']}/gf_exact")
        speedup = f"graspforce {r['daqp_solve_ns'] / criterion:.3g}x faster" if criterion else "no criterion median to compare"
        print(
            f"{r['case']}: DAQP {r['daqp_version']} solve phase {r['daqp_solve_ns']:.0f} ns (graspforce's criterion "
            f"median {criterion or 0:.0f} ns, {speedup}), setup {r['daqp_setup_ns']:.0f} ns, daqp.solve call "
            f"{r['daqp_call_ns']:.0f} ns, {r['daqp_iterations']} iterations; graspforce through Python "
            f"{r['gf_python_ns']:.0f} ns (call / call {r['daqp_call_ns'] / r['gf_python_ns']:.3g}x); "
            f"||f|| = {r['force_norm']:.10f}, forces within {r['forces_max_diff']:.1e} of graspforce's"
        )
    os.makedirs(SIDE, exist_ok=True)
    path = os.path.join(SIDE, "daqp.json")
    with open(path, "w") as f:
        json.dump(records, f, indent=1)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
