"""The shared test vectors (tests/data/vectors.json, grasp format of docs/grasp-format.md) through
the package: every verdict, expected norm and force, and the acceptance figures of every success
(ported from the former python/test_vectors.py)."""

import json
import math

import numpy as np
import pytest

import graspforce as gf
from paper import ROOT

VECTORS = ROOT / "tests" / "data" / "vectors.json"

# What the file holds: the numbers of tests/vectors.rs and cpp_tests/vectors.hpp (update all three
# when the file changes), so a file that parses to fewer cases, or a skipped case, fails.
EXPECTED_COUNTS = {
    "grasps": 46,
    "cases": 64,
    "infeasible": 6,
    "with_norm": 11,
    "with_forces": 9,
    "matrix_grasps": 2,
    "matrix_cases": 12,
    "limited_grasps": 21,
    "per_contact_limited_grasps": 6,
    "cone_cases": 13,
}

FRICTION_MODELS = {
    "outer_pyramid": gf.FrictionModel.OUTER_PYRAMID,
    "inner_pyramid": gf.FrictionModel.INNER_PYRAMID,
    "exact_cone": gf.FrictionModel.EXACT_CONE,
}
METHODS = {"exact": gf.Method.EXACT, "dual_gradient": gf.Method.DUAL_GRADIENT}
STATUSES = {"optimal": gf.Status.OK, "infeasible": gf.Status.INFEASIBLE}
GRASP_KEYS = {"name", "contacts", "grasp_matrix", "friction", "models", "normal_force_limits", "options", "cases"}
CONTACT_KEYS = {"position", "normal", "tangent", "friction", "model"}
OPTION_KEYS = {"friction_model", "pyramid_faces", "method", "step_size", "tolerance", "max_iterations"}


class FormatError(ValueError):
    """The file does not follow docs/grasp-format.md."""


def only(obj, keys, where):
    """obj is an object with no key outside keys (unknown keys are errors)."""
    if not isinstance(obj, dict):
        raise FormatError(f"{where}: expected an object")
    unknown = set(obj) - set(keys)
    if unknown:
        raise FormatError(f"{where}: unknown keys {sorted(unknown)}")
    return obj


def number(x, where):
    # bool is an int in Python, and not a number of the format.
    if isinstance(x, bool) or not isinstance(x, (int, float)):
        raise FormatError(f"{where}: expected a number, found {x!r}")
    return float(x)


def numbers(xs, count, where):
    if not isinstance(xs, list) or len(xs) != count:
        raise FormatError(f"{where}: expected {count} numbers")
    return [number(x, where) for x in xs]


def named(values, name, where):
    if name not in values:
        raise FormatError(f"{where}: unknown value {name!r}")
    return values[name]


def check_model(model, where):
    """Only hard contacts are solved by this library version; the others are refused, not skipped."""
    kind = only(model, {"kind", "torsion"}, where).get("kind")
    if kind == "hard":
        only(model, {"kind"}, where)
    elif kind in ("soft", "frictionless"):
        raise FormatError(f"{where}: contact model {kind!r} is not supported by this version")
    else:
        raise FormatError(f"{where}: unknown contact model {kind!r}")


def limit_values(value, n, where):
    """One value or one per contact; null (unbounded) reads as math.inf."""

    def read(x):
        return math.inf if x is None else number(x, where)

    if not isinstance(value, list):
        return [read(value)] * n
    if len(value) != n:
        raise FormatError(f"{where}: one limit per contact")
    return [read(x) for x in value]


def parse(document):
    """The grasps of a document, checked against the format."""
    only(document, {"format", "version", "description", "grasps"}, "file")
    if document.get("format") != "graspforce-grasps" or document.get("version") != 1:
        raise FormatError("not a graspforce-grasps file of version 1")
    return [Grasp(g) for g in document["grasps"]]


class Grasp:
    def __init__(self, g):
        self.name = g["name"]
        only(g, GRASP_KEYS, self.name)
        if ("contacts" in g) == ("grasp_matrix" in g):
            raise FormatError(f"{self.name}: either contacts or grasp_matrix")
        self.contacts = self.grasp_matrix = None
        if "contacts" in g:
            rows = [self.contact(c, i) for i, c in enumerate(g["contacts"])]
            # positions, normals, tangents (n x 3 each) and friction (n)
            self.contacts = tuple(np.array(column) for column in zip(*rows))
            self.n = len(rows)
        else:
            for m in g.get("models", []):
                check_model(m, f"{self.name} models")
            self.friction = np.array(numbers(g["friction"], len(g["friction"]), f"{self.name} friction"))
            self.n = len(self.friction)
            columns = g["grasp_matrix"]
            if len(columns) != 3 * self.n:
                raise FormatError(f"{self.name}: 3 columns per hard contact")
            self.grasp_matrix = np.array([numbers(col, 6, f"{self.name} grasp_matrix") for col in columns]).T
        self.overrides = self.read_options(only(g.get("options", {}), OPTION_KEYS, f"{self.name} options"))
        self.per_contact_limits = None
        self.limited = "normal_force_limits" in g
        if self.limited:
            self.read_limits(only(g["normal_force_limits"], {"min", "max"}, f"{self.name} limits"))
        self.options = gf.options(**self.overrides)
        if not g["cases"]:
            raise FormatError(f"{self.name}: a grasp needs cases")
        self.cases = [Case(c, self) for c in g["cases"]]

    def contact(self, c, i):
        where = f"{self.name} contact {i}"
        only(c, CONTACT_KEYS, where)
        if "model" in c:
            check_model(c["model"], where)
        return (
            numbers(c["position"], 3, where),
            numbers(c["normal"], 3, where),
            numbers(c.get("tangent", [0.0, 0.0, 0.0]), 3, where),
            number(c["friction"], where),
        )

    def read_options(self, o):
        overrides = {}
        if "friction_model" in o:
            overrides["friction_model"] = named(FRICTION_MODELS, o["friction_model"], f"{self.name} friction_model")
        if "method" in o:
            overrides["method"] = named(METHODS, o["method"], f"{self.name} method")
        for key in ("pyramid_faces", "max_iterations"):
            if key in o:
                overrides[key] = int(o[key])
        for key in ("step_size", "tolerance"):
            if key in o:
                overrides[key] = number(o[key], f"{self.name} {key}")
        return overrides

    def read_limits(self, limits):
        where = f"{self.name} normal_force_limits"
        if limits.get("min", 0.0) is None:
            raise FormatError(f"{where}: min cannot be null")
        lo = limit_values(limits.get("min", 0.0), self.n, where)
        hi = limit_values(limits.get("max"), self.n, where)
        if any(isinstance(limits.get(k), list) for k in ("min", "max")):
            self.per_contact_limits = (lo, hi)
        else:
            self.overrides["min_normal_force"], self.overrides["max_normal_force"] = lo[0], hi[0]

    def solver(self):
        if self.contacts is not None:
            solver = gf.Solver.from_contacts(*self.contacts, options=self.options)
        else:
            solver = gf.Solver.from_grasp_matrix(self.grasp_matrix, self.friction, self.options)
        if self.per_contact_limits:
            solver.set_normal_force_limits(*self.per_contact_limits)
        return solver


class Case:
    def __init__(self, c, grasp):
        self.name = f"{grasp.name}/{c['name']}"
        only(c, {"name", "wrench", "expect"}, self.name)
        self.wrench = np.array(numbers(c["wrench"], 6, self.name))
        e = only(c["expect"], {"status", "force_norm", "forces", "tolerance"}, self.name)
        self.status = named(STATUSES, e["status"], f"{self.name} status")
        self.norm = e.get("force_norm")
        self.forces = None if "forces" not in e else np.array(numbers(e["forces"], 3 * grasp.n, self.name))
        self.tolerance = None
        if self.norm is not None or self.forces is not None:
            if self.status != gf.Status.OK:
                raise FormatError(f"{self.name}: an infeasible case has no expected figures")
            self.tolerance = number(e["tolerance"], self.name)


def counts(grasps):
    cases = [c for g in grasps for c in g.cases]
    return {
        "grasps": len(grasps),
        "cases": len(cases),
        "infeasible": sum(c.status == gf.Status.INFEASIBLE for c in cases),
        "with_norm": sum(c.norm is not None for c in cases),
        "with_forces": sum(c.forces is not None for c in cases),
        "matrix_grasps": sum(g.grasp_matrix is not None for g in grasps),
        "matrix_cases": sum(len(g.cases) for g in grasps if g.grasp_matrix is not None),
        "limited_grasps": sum(g.limited for g in grasps),
        "per_contact_limited_grasps": sum(g.per_contact_limits is not None for g in grasps),
        "cone_cases": sum(len(g.cases) for g in grasps if g.options.friction_model == gf.FrictionModel.EXACT_CONE),
    }


GRASPS = parse(json.loads(VECTORS.read_text()))


def test_the_file_holds_the_expected_counts():
    assert counts(GRASPS) == EXPECTED_COUNTS


@pytest.mark.parametrize("grasp", GRASPS, ids=[g.name for g in GRASPS])
def test_every_vector_gets_its_verdict_norm_and_forces(grasp):
    # One solver per grasp: its cases run in order on it, warm started as a user would.
    with grasp.solver() as solver:
        for case in grasp.cases:
            check(case, solver)


def check(case, solver):
    solver.set_wrench(case.wrench)
    report = solver.solve()
    assert report.status == case.status, f"{case.name}: {gf.status_string(report.status)}"
    if case.status != gf.Status.OK:
        with pytest.raises(gf.GraspforceError) as caught:
            solver.forces()
        assert caught.value.status == gf.Status.NOT_SOLVED
        return
    f = solver.forces()
    residual = solver.grasp_matrix() @ f + case.wrench
    assert np.linalg.norm(f) == pytest.approx(report.force_norm, abs=1e-12 * report.force_norm), case.name
    assert np.linalg.norm(residual) <= 1e-9 * (np.linalg.norm(case.wrench) + report.force_norm), case.name
    assert solver.evaluate(f).model_violation <= 1e-9 * report.force_norm, case.name
    if case.norm is not None:
        assert report.force_norm == pytest.approx(case.norm, abs=case.tolerance), case.name
    if case.forces is not None:
        worst = np.max(np.abs(f - case.forces))
        assert worst <= case.tolerance, f"{case.name}: forces {f} vs {case.forces}"


def document(contact_extra=None, limits=None):
    contact = {"position": [0, 0, 0], "normal": [0, 0, 1], "friction": 0.5}
    contact.update(contact_extra or {})
    grasp = {
        "name": "g",
        "contacts": [contact],
        "cases": [{"name": "c", "wrench": [0] * 6, "expect": {"status": "optimal"}}],
    }
    if limits is not None:
        grasp["normal_force_limits"] = limits
    return {"format": "graspforce-grasps", "version": 1, "grasps": [grasp]}


def test_format_defaults_and_unbounded_limits():
    (grasp,) = parse(document(limits={"min": 0.5, "max": None}))
    assert (grasp.options.min_normal_force, grasp.options.max_normal_force) == (0.5, math.inf)
    (grasp,) = parse(document(limits={"min": [0.5], "max": [None]}))
    assert grasp.per_contact_limits == ([0.5], [math.inf])
    (grasp,) = parse(document({"model": {"kind": "hard"}}))
    assert list(grasp.contacts[2][0]) == [0.0, 0.0, 0.0]


@pytest.mark.parametrize(
    "extra, limits",
    [
        ({"frixion": 0.5}, None),
        ({"model": {"kind": "sticky"}}, None),
        ({"model": {"kind": "hard", "torsion": 0.1}}, None),
        ({"model": {"kind": "soft", "torsion": 0.1}}, None),
        ({"position": [0, 0]}, None),
        ({}, {"max": "inf"}),
        ({}, {"min": None}),
        ({}, {"min": [0.1, 0.2]}),
    ],
)
def test_format_refuses_unknown_or_unsupported_input(extra, limits):
    with pytest.raises(FormatError):
        parse(document(extra, limits))
