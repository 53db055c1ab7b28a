#!/usr/bin/env python3
"""The paper's Examples 1 and 2 through the Python package (pip install ./python): the paper's
printed numbers beside both methods. Exits 1 on a mismatch.

    python3 examples/paper_examples.py
"""

import math
import sys

import numpy as np

import graspforce as gf

S3 = math.sqrt(3.0)
# The paper's grasp matrix (exact entries, docs/design.md section 2), row by row; contact 3's frame is
# the paper's left-handed one, so the forces compare component by component.
ROWS = [
    [-S3 / 2, 0.5, 0, 1, 0, 0, -S3 / 2, 0.5, 0],
    [-0.5, -S3 / 2, 0, 0, 1, 0, 0.5, S3 / 2, 0],
    [0, 0, 1, 0, 0, 1, 0, 0, 1],
    [0, 0, 1.5 * S3, 0, 0, 0, 0, 0, -1.5 * S3],
    [0, 0, -0.5, 0, 0, 1, 0, 0, -0.5],
    [2, -S3, 0, 0, -1, 0, -2, S3, 0],
]
GRASP = np.array(ROWS)

EXAMPLES = [
    # name, wrench, printed forces, printed norm, printed iterations, exact optimum
    ("Example 1", [0, 0, -1, 0, 0, 0], [1.1108, 0.0891, 0.3333, 1.8348, 0.0, 0.3333, 1.1108, 0.0891, 0.3333],
     2.4867, 730, 2.4872326232),
    ("Example 2", [1, -2, 5, -4, 1, 2], [4.1229, -1.1030, -0.5635, 8.9113, -0.8877, -2.3333, 7.0107, 0.5643, -2.1031],
     12.5725, 888, 12.5732000947),
]

METHODS = [
    ("dual gradient", gf.options(method=gf.Method.DUAL_GRADIENT, step_size=0.7, tolerance=1e-4)),
    ("exact", gf.options()),
]


def main():
    print(f"graspforce {gf.__version__} through the Python package")
    mismatches = 0
    for name, wrench, printed, printed_norm, printed_iterations, optimum in EXAMPLES:
        print(f"\n{name}: report ||f|| = {printed_norm}, {printed_iterations} iterations")
        for method, opts in METHODS:
            with gf.Solver.from_grasp_matrix(GRASP, [0.3] * 3, opts) as solver:
                solver.set_wrench(wrench)
                report = solver.solve()
                forces = solver.forces()
            print(f"  {method:14s} ||f|| = {report.force_norm:.10f}, {report.iterations} iterations, "
                  f"||Gf+w|| = {report.equilibrium_residual:.1e}")
            if method == "exact":
                ok = abs(report.force_norm - optimum) <= 1e-9
            else:
                ok = np.max(np.abs(forces - np.array(printed))) <= 1.5e-3
            if not ok:
                print(f"MISMATCH: {name}, {method}")
                mismatches += 1
    print("\nall numbers agree" if mismatches == 0 else f"\n{mismatches} mismatch(es)")
    return 1 if mismatches else 0


if __name__ == "__main__":
    sys.exit(main())
