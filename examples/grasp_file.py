#!/usr/bin/env python3
"""Solves every case of a grasp file (docs/grasp-format.md) with the Python package and checks it
against the file's expectations: the status, and the norm and forces where the file gives them.
Exits 1 on a mismatch.

    python3 examples/grasp_file.py [FILE]        # default: the shared test vectors
"""

import pathlib
import sys

import numpy as np

import graspforce as gf

DEFAULT = pathlib.Path(__file__).resolve().parent.parent / "tests" / "data" / "vectors.json"


def check(grasp: gf.Grasp) -> list:
    """The mismatches of one grasp's cases, solved in order on one solver (warm started)."""
    wrong = []
    with grasp.solver() as solver:
        for case in grasp.cases:
            solver.set_wrench(case.wrench)
            report = solver.solve()
            where = f"{grasp.name}/{case.name}"
            if report.status != case.status:
                wrong.append(f"{where}: {gf.status_string(report.status)}, expected {gf.status_string(case.status)}")
                continue
            if case.force_norm is not None and abs(report.force_norm - case.force_norm) > case.tolerance:
                wrong.append(f"{where}: ||f|| = {report.force_norm!r}, expected {case.force_norm!r}")
            if case.forces is not None and np.max(np.abs(solver.forces() - case.forces)) > case.tolerance:
                wrong.append(f"{where}: forces {solver.forces()}, expected {case.forces}")
    return wrong


def main() -> int:
    path = sys.argv[1] if len(sys.argv) > 1 else DEFAULT
    grasps = gf.load(path)
    wrong = [line for grasp in grasps for line in check(grasp)]
    cases = sum(len(g.cases) for g in grasps)
    for line in wrong:
        print(line)
    print(f"{len(grasps)} grasps, {cases} cases: {'all as expected' if not wrong else f'{len(wrong)} mismatches'}")
    return 1 if wrong else 0


if __name__ == "__main__":
    sys.exit(main())
