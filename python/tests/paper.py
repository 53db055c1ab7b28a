"""The report's three-finger grasp and wrenches (docs/design.md §2), shared by the tests."""

import importlib.util
import math
import sys
from pathlib import Path

import numpy as np

import graspforce as gf

ROOT = Path(__file__).resolve().parents[2]

S3 = math.sqrt(3.0)
EX1 = [0.0, 0.0, -1.0, 0.0, 0.0, 0.0]
EX2 = [1.0, -2.0, 5.0, -4.0, 1.0, 2.0]

POSITIONS = np.array([[0.5, 1.5 * S3, 0.0], [-1.0, 0.0, 0.0], [0.5, -1.5 * S3, 0.0]])
NORMALS = np.array([[-S3 / 2, -0.5, 0.0], [1.0, 0.0, 0.0], [-S3 / 2, 0.5, 0.0]])
TANGENTS = np.array([[0.5, -S3 / 2, 0.0], [0.0, 1.0, 0.0], [0.5, S3 / 2, 0.0]])
FRICTION = 0.3


def solver(options=None):
    """A solver of the report's grasp (friction 0.3)."""
    return gf.Solver.from_contacts(POSITIONS, NORMALS, TANGENTS, FRICTION, options)


def solved(wrench, options=None):
    s = solver(options)
    s.set_wrench(wrench)
    return s, s.solve()


def solve_copy(solver):
    """Solves a solver received by pickling (in a worker process): its status, norm and forces."""
    report = solver.solve()
    return int(report.status), report.force_norm, solver.forces()


def example(name):
    """The module of examples/<name>.py, imported once (and registered in sys.modules, so that
    its functions pickle)."""
    if name not in sys.modules:
        spec = importlib.util.spec_from_file_location(name, ROOT / "examples" / f"{name}.py")
        module = importlib.util.module_from_spec(spec)
        sys.modules[name] = module
        spec.loader.exec_module(module)
    return sys.modules[name]
