"""The shared test vectors (tests/data/vectors.json, grasp format of docs/grasp-format.md) through
the package: every verdict, expected norm and force, and the acceptance figures of every success
(ported from the former python/test_vectors.py). The file is read by graspforce.grasps, whose
format rules are tested in test_grasps.py."""

import numpy as np
import pytest

import graspforce as gf
from paper import ROOT

VECTORS = ROOT / "tests" / "data" / "vectors.json"

# What the file holds: the numbers of tests/vectors.rs and cpp_tests/vectors.hpp (update all three
# when the file changes), so a file that parses to fewer cases, or a skipped case, fails.
EXPECTED_COUNTS = {
    "grasps": 66,
    "cases": 92,
    "infeasible": 11,
    "with_norm": 16,
    "with_forces": 14,
    "matrix_grasps": 3,
    "matrix_cases": 13,
    "limited_grasps": 29,
    "per_contact_limited_grasps": 6,
    "cone_cases": 27,
}


def counts(grasps):
    cases = [c for g in grasps for c in g.cases]
    return {
        "grasps": len(grasps),
        "cases": len(cases),
        "infeasible": sum(c.status == gf.Status.INFEASIBLE for c in cases),
        "with_norm": sum(c.force_norm is not None for c in cases),
        "with_forces": sum(c.forces is not None for c in cases),
        "matrix_grasps": sum(g.grasp_matrix is not None for g in grasps),
        "matrix_cases": sum(len(g.cases) for g in grasps if g.grasp_matrix is not None),
        "limited_grasps": sum(g.limits is not None for g in grasps),
        "per_contact_limited_grasps": sum(g.limits is not None and g.limits.per_contact for g in grasps),
        "cone_cases": sum(len(g.cases) for g in grasps if g.settings().friction_model == gf.FrictionModel.EXACT_CONE),
    }


GRASPS = gf.load(VECTORS)


def test_the_file_holds_the_expected_counts():
    assert counts(GRASPS) == EXPECTED_COUNTS


@pytest.mark.parametrize("grasp", GRASPS, ids=[g.name for g in GRASPS])
def test_every_vector_gets_its_verdict_norm_and_forces(grasp):
    # One solver per grasp: its cases run in order on it, warm started as a user would.
    with grasp.solver() as solver:
        for case in grasp.cases:
            check(case, solver, grasp)


def objective_norm(grasp, f):
    """`||f||` as the library minimises it: a soft finger's torsion counted as the force
    `mu tau / gamma` (docs/design.md §8)."""
    weights = []
    for mu, model in zip(grasp.friction, grasp.models or [gf.Model.hard()] * len(grasp.friction)):
        weights += {"hard": [1.0] * 3, "frictionless": [1.0]}.get(model.kind) or [1.0] * 3 + [mu / model.torsion]
    return float(np.linalg.norm(np.asarray(weights) * f))


def check(case, solver, grasp):
    solver.set_wrench(case.wrench)
    report = solver.solve()
    name = f"{grasp.name}/{case.name}"
    assert report.status == case.status, f"{name}: {gf.status_string(report.status)}"
    if case.status != gf.Status.OK:
        with pytest.raises(gf.GraspforceError) as caught:
            solver.forces()
        assert caught.value.status == gf.Status.NOT_SOLVED
        return
    f = solver.forces()
    residual = solver.grasp_matrix() @ f + case.wrench
    assert objective_norm(grasp, f) == pytest.approx(report.force_norm, abs=1e-12 * report.force_norm), name
    assert np.linalg.norm(residual) <= 1e-9 * (np.linalg.norm(case.wrench) + report.force_norm), name
    assert solver.evaluate(f).model_violation <= 1e-9 * report.force_norm, name
    if case.force_norm is not None:
        assert report.force_norm == pytest.approx(case.force_norm, abs=case.tolerance), name
    if case.forces is not None:
        worst = np.max(np.abs(f - case.forces))
        assert worst <= case.tolerance, f"{name}: forces {f} vs {case.forces}"
