#!/usr/bin/env python3
"""Writes tests/data/vectors.json, the test vectors shared by the Rust, C++ and Python suites, in
the grasp format of docs/grasp-format.md.

Standard library only. Deterministic: the random cases come from fixed seeds, every number is
written by json (repr: the shortest form that round-trips), so the file is byte-identical on every
run.

    python3 tests/data/make_vectors.py            # rewrite vectors.json
    python3 tests/data/make_vectors.py --check    # exit 1 if vectors.json is stale

Verdicts come from construction, never from graspforce:
  * optimal: the wrench is w = -sum_i [F_i; p_i x F_i] for contact forces F_i whose tangential
    part is at most 0.95 mu cos(pi/m) fn, i.e. strictly inside the inscribed circle of both
    pyramids (outer and inner) whatever the orientation of the pyramid, and inside the cone;
    normal-force limits, if any, bracket those fn;
  * infeasible: the wrench lies outside range(G) (torque about the line through the contacts), or
    needs a net force no contact forces within fmax can make, or pulls an object off a table.
Expected norms come from the report's examples (docs/design.md section 2). Expected forces are
given where this script proves them: the minimum-norm solution f_p = -G^T (G G^T)^-1 w of the
equilibrium alone, computed here, lies strictly inside the friction model, so it is the optimum.

Contact models (docs/design.md section 8): soft fingers ([fn, ft1, ft2, tau], grasp-matrix column
[0; n] for tau) and frictionless contacts ([fn], column [n; p x n]). The solver's objective counts
a soft finger's torsion as the force tau' = mu tau / gamma, so f_p is computed with the torsion
column scaled by gamma / mu and its tau' turned back into tau. Mixed grasps use the outer pyramid
and the exact cone only: a force with ||(ft1, ft2, tau')|| < mu fn is inside the elliptic set and
so inside the outer pyramid that contains it. The soft pinch's expectations are the closed forms of
docs/design.md section 8: a moment T about the fingers' axis is held with fn = T / (2 gamma) and
tau = T / 2 on each finger, and a squeeze limited to F holds at most 2 gamma F.
"""

import json
import math
import random
import sys
from pathlib import Path

S3 = math.sqrt(3.0)
MU = 0.3
OUTER, INNER, CONE = "outer_pyramid", "inner_pyramid", "exact_cone"
EXACT = "exact"
# Absolute tolerance of the forces proven by f_p: the solver's and this script's round-off on
# forces of order 1.
FORCE_TOLERANCE = 1e-9
# f_p counts as strictly inside the model when every constraint holds with this margin
# (relative to ||f_p||), far above the round-off of either computation.
INTERIOR_MARGIN = 1e-6


def sub(a, b):
    return [a[k] - b[k] for k in range(3)]


def scale(s, a):
    return [s * x for x in a]


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def unit(a):
    return scale(1.0 / math.sqrt(dot(a, a)), a)


def tangent_basis(n):
    """Any orthonormal pair spanning the plane orthogonal to the unit vector n."""
    seed = [1.0, 0.0, 0.0] if abs(n[0]) < 0.9 else [0.0, 1.0, 0.0]
    u = unit(sub(seed, scale(dot(seed, n), n)))
    return u, cross(n, u)


def contact_frame(normal, tangent):
    """The documented local frame (docs/design.md section 1): n normalised; t1 the given tangent,
    or without one the object axis least aligned with n (lowest index on ties), made orthogonal
    to n; t2 = n x t1."""
    n = unit(normal)
    if all(x == 0.0 for x in tangent):
        least = min(range(3), key=lambda k: (abs(n[k]), k))
        seed = [1.0 if k == least else 0.0 for k in range(3)]
    else:
        seed = unit(tangent)
    t1 = unit(sub(seed, scale(dot(seed, n), n)))
    return n, t1, cross(n, t1)


class Case:
    """One wrench of a grasp and what the solve must answer."""

    def __init__(self, name, wrench, status="optimal", norm=None):
        self.name = name
        self.wrench = [float(x) for x in wrench]
        self.status = status
        self.norm = norm  # (value, tolerance) or None
        self.forces = None

    def json(self):
        expect = {"status": self.status}
        tolerances = []
        if self.norm is not None:
            expect["force_norm"] = self.norm[0]
            tolerances.append(self.norm[1])
        if self.forces is not None:
            expect["forces"] = self.forces
            tolerances.append(FORCE_TOLERANCE)
        if tolerances:
            expect["tolerance"] = max(tolerances)
        return {"name": self.name, "wrench": self.wrench, "expect": expect}


class Grasp:
    """Contacts (or a grasp matrix), limits and options shared by its cases."""

    def __init__(self, name, options=(OUTER, 12, EXACT)):
        self.name = name
        self.options = options
        self.contacts = None  # list of (p, n, t, mu)
        self.explicit_model = False  # write each contact's (default) model
        self.models = None  # one model per contact: HARD, FRICTIONLESS or soft(gamma); None: all hard
        self.columns = None  # grasp matrix columns (6 numbers each)
        self.friction = None
        self.limits = None  # (min, max): numbers, or lists of per-contact numbers
        self.cases = []

    def model_list(self):
        return self.models if self.models is not None else [HARD] * len(self.mu())

    def grasp_columns(self, scaled=False):
        """G's columns, each contact's as many as its model has components; `scaled`: a soft
        finger's torsion column times gamma / mu (the column of tau', the solver's variable)."""
        if self.columns is not None:
            columns = [list(c) for c in self.columns]
            if scaled:
                for offset, model, mu in zip(offsets(self.model_list()), self.model_list(), self.mu()):
                    if model[0] == "soft":
                        columns[offset + 3] = scale(model[1] / mu, columns[offset + 3])
            return columns
        columns = []
        for (p, n, t, mu), model in zip(self.contacts, self.model_list()):
            frame = contact_frame(n, t)
            for e in frame[: components(model)]:
                columns.append(e + cross(p, e))
            if model[0] == "soft":
                columns.append([0.0, 0.0, 0.0] + scale(model[1] / mu if scaled else 1.0, frame[0]))
        return columns

    def mu(self):
        return self.friction if self.contacts is None else [c[3] for c in self.contacts]

    def limit_of(self, which, i):
        if self.limits is None:
            return 0.0 if which == 0 else math.inf
        value = self.limits[which]
        return value[i] if isinstance(value, list) else value

    def strictly_inside(self, f):
        """f strictly inside every constraint of the friction model and the limits."""
        model, faces, _ = self.options
        margin = INTERIOR_MARGIN * math.sqrt(dot(f, f))
        for i, (mu, kind, at) in enumerate(zip(self.mu(), self.model_list(), offsets(self.model_list()))):
            fn, t1, t2 = (f[at : at + 3] + [0.0, 0.0])[:3]
            if kind[0] == "frictionless":
                worst = -fn
            elif kind[0] == "soft":
                assert model != INNER, "the inner soft pyramid has no interior bound in this script"
                worst = math.sqrt(t1 * t1 + t2 * t2 + (mu * f[at + 3] / kind[1]) ** 2) - mu * fn
            elif model == CONE:
                worst = math.hypot(t1, t2) - mu * fn
            else:
                mu_face = mu * (math.cos(math.pi / faces) if model == INNER else 1.0)
                worst = max(
                    -mu_face * fn + math.cos(2 * math.pi * k / faces) * t1 + math.sin(2 * math.pi * k / faces) * t2
                    for k in range(faces)
                )
            worst = max(worst, self.limit_of(0, i) - fn, fn - self.limit_of(1, i))
            if worst > -margin:
                return False
        return True

    def prove_forces(self):
        """Sets each optimal case's forces where f_p is strictly inside the model."""
        g = self.grasp_columns(scaled=True)
        for case in self.cases:
            if case.status != "optimal" or case.forces is not None:
                continue
            fp = min_norm_solution(g, case.wrench)
            if fp is None:
                continue
            for at, model, mu in zip(offsets(self.model_list()), self.model_list(), self.mu()):
                if model[0] == "soft":
                    fp[at + 3] *= model[1] / mu
            if self.strictly_inside(fp):
                case.forces = fp

    def json(self):
        out = {"name": self.name}
        if self.contacts is not None:
            out["contacts"] = []
            for (p, n, t, mu), model in zip(self.contacts, self.model_list()):
                c = {"position": p, "normal": n, "tangent": t}
                if model != FRICTIONLESS:
                    c["friction"] = mu
                if self.explicit_model or self.models is not None:
                    c["model"] = model_json(model)
                out["contacts"].append(c)
        else:
            out["grasp_matrix"] = self.columns
            out["friction"] = self.friction
            if self.models is not None:
                out["models"] = [model_json(m) for m in self.models]
        if self.limits is not None:
            lo, hi = self.limits
            unbounded = lambda x: None if x == math.inf else x  # noqa: E731
            out["normal_force_limits"] = {
                "min": lo,
                "max": [unbounded(x) for x in hi] if isinstance(hi, list) else unbounded(hi),
            }
        model, faces, method = self.options
        out["options"] = {"friction_model": model, "pyramid_faces": faces, "method": method}
        out["cases"] = [c.json() for c in self.cases]
        return out


HARD = ("hard",)
FRICTIONLESS = ("frictionless",)


def soft(gamma):
    return ("soft", gamma)


def components(model):
    return {"hard": 3, "soft": 4, "frictionless": 1}[model[0]]


def offsets(models):
    """Each contact's first index in the force vector."""
    out, at = [], 0
    for m in models:
        out.append(at)
        at += components(m)
    return out


def model_json(model):
    return {"kind": "soft", "torsion": model[1]} if model[0] == "soft" else {"kind": model[0]}


def solve6(a, b):
    """a x = b for a 6 x 6 matrix by Gaussian elimination with partial pivoting; None if a pivot
    falls below 1e-12 of the largest entry (rank deficient to working accuracy)."""
    m = [row[:] + [rhs] for row, rhs in zip(a, b)]
    big = max(abs(x) for row in a for x in row)
    for col in range(6):
        pivot = max(range(col, 6), key=lambda r: abs(m[r][col]))
        if abs(m[pivot][col]) <= 1e-12 * big:
            return None
        m[col], m[pivot] = m[pivot], m[col]
        for r in range(col + 1, 6):
            factor = m[r][col] / m[col][col]
            for c in range(col, 7):
                m[r][c] -= factor * m[col][c]
    x = [0.0] * 6
    for r in range(5, -1, -1):
        x[r] = (m[r][6] - sum(m[r][c] * x[c] for c in range(r + 1, 6))) / m[r][r]
    return x


def min_norm_solution(columns, w):
    """f_p = -G^T (G G^T)^-1 w, the least-norm f with G f = -w; None unless G has rank 6."""
    ggt = [[sum(col[r] * col[c] for col in columns) for c in range(6)] for r in range(6)]
    y = solve6(ggt, [-x for x in w])
    if y is None:
        return None
    return [dot(col, y) for col in columns]


# --- The report's grasp (docs/design.md section 2) ---------------------------------------------------

REPORT_G = [
    [-S3 / 2, 0.5, 0.0, 1.0, 0.0, 0.0, -S3 / 2, 0.5, 0.0],
    [-0.5, -S3 / 2, 0.0, 0.0, 1.0, 0.0, 0.5, S3 / 2, 0.0],
    [0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0],
    [0.0, 0.0, 1.5 * S3, 0.0, 0.0, 0.0, 0.0, 0.0, -1.5 * S3],
    [0.0, 0.0, -0.5, 0.0, 0.0, 1.0, 0.0, 0.0, -0.5],
    [2.0, -S3, 0.0, 0.0, -1.0, 0.0, -2.0, S3, 0.0],
]

REPORT_CONTACTS = [
    ([0.5, 1.5 * S3, 0.0], [-S3 / 2, -0.5, 0.0], [0.5, -S3 / 2, 0.0], MU),
    ([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], MU),
    ([0.5, -1.5 * S3, 0.0], [-S3 / 2, 0.5, 0.0], [0.5, S3 / 2, 0.0], MU),
]

EX1 = [0.0, 0.0, -1.0, 0.0, 0.0, 0.0]
EX2 = [1.0, -2.0, 5.0, -4.0, 1.0, 2.0]
# Exact optima of the outer pyramid, m = 12 (docs/design.md section 2); their 10 decimals set the tolerance.
EX1_NORM = (2.4872326232, 1e-9)
EX2_NORM = (12.5732000947, 1e-9)
# The exact Coulomb cone's optima of the same examples (docs/design.md section 2).
EX1_CONE_NORM = (2.5381675613, 1e-9)
EX2_CONE_NORM = (13.035099086, 1e-9)
# Example 3, rotation step k of 100: the exact optimum at k = 0, Table 1's printed norms
# (the report's early-stopped dual gradient, about 1e-3 from the optimum) at the quarter turns.
EX3_NORMS = {0: (0.7265971404, 1e-9), 25: (1.9913, 2e-3), 50: (0.9999, 2e-3), 75: (1.9913, 2e-3)}


def report_grasp(name, geometry, options=(OUTER, 12, EXACT)):
    g = Grasp(name, options)
    if geometry:
        g.contacts = [(list(p), list(n), list(t), mu) for p, n, t, mu in REPORT_CONTACTS]
        g.explicit_model = True
    else:
        g.columns = [[REPORT_G[r][c] for r in range(6)] for c in range(9)]
        g.friction = [MU] * 3
    return g


def ex3_wrench(k):
    a = 2.0 * math.pi * k / 100.0
    return [math.cos(a), math.sin(a), 0.0, 0.0, 0.0, 0.0]


def report_grasps():
    matrix = report_grasp("report_grasp_matrix", geometry=False)
    matrix.cases = [Case("ex1", EX1, norm=EX1_NORM), Case("ex2", EX2, norm=EX2_NORM)]
    matrix.cases += [Case(f"ex3_step{k:02d}", ex3_wrench(k), norm=EX3_NORMS.get(k)) for k in (0, 10, 25, 40, 50, 60, 75, 90)]
    contacts = report_grasp("report_contacts", geometry=True)
    contacts.cases = [Case("ex1", EX1, norm=EX1_NORM), Case("ex2", EX2, norm=EX2_NORM)]
    inner = report_grasp("report_contacts_inner_m5", geometry=True, options=(INNER, 5, EXACT))
    inner.cases = [Case("ex2", EX2)]
    cone_contacts = report_grasp("report_contacts_cone", geometry=True, options=(CONE, 12, EXACT))
    cone_contacts.cases = [Case("ex1", EX1, norm=EX1_CONE_NORM)]
    cone_matrix = report_grasp("report_grasp_matrix_cone", geometry=False, options=(CONE, 12, EXACT))
    cone_matrix.cases = [Case("ex2", EX2, norm=EX2_CONE_NORM), Case("ex3_step00", ex3_wrench(0), norm=EX3_NORMS[0])]
    return [matrix, contacts, inner, cone_contacts, cone_matrix]


# --- Wrenches built from contact forces ------------------------------------------------------


def interior_force(rng, n, mu, faces, fn):
    """An object-frame force with normal part fn along n, strictly inside both pyramids."""
    u, v = tangent_basis(n)
    r = rng.uniform(0.0, 0.95) * mu * math.cos(math.pi / faces) * fn
    phi = rng.uniform(0.0, 2.0 * math.pi)
    return [fn * n[k] + r * (math.cos(phi) * u[k] + math.sin(phi) * v[k]) for k in range(3)]


def wrench_balanced_by(contacts, forces):
    """w = -sum_i [F_i; p_i x F_i]: the wrench the forces F_i hold, G f = -w."""
    w = [0.0] * 6
    for (p, _, _, _), f in zip(contacts, forces):
        m = cross(p, f)
        for k in range(3):
            w[k] -= f[k]
            w[3 + k] -= m[k]
    return w


def random_unit(rng):
    return unit([rng.gauss(0.0, 1.0) for _ in range(3)])


def random_contacts(rng, count):
    """Points on the unit sphere, normals roughly inward, tangents random, zero or skewed."""
    contacts = []
    for i in range(count):
        p = random_unit(rng)
        n = unit([-p[k] + 0.3 * rng.gauss(0.0, 1.0) for k in range(3)])
        n = scale(rng.uniform(0.5, 2.0), n)  # the library normalises
        t = [0.0, 0.0, 0.0] if i % 2 == 0 else [rng.gauss(0.0, 1.0) for _ in range(3)]
        contacts.append((p, n, t, rng.uniform(0.2, 1.0)))
    return contacts


def feasible_grasp(rng, name, contacts, options, limits=None, case_name="held"):
    """A grasp with one wrench balanced by interior forces. limits "uniform": one pair brackets
    every normal force; "per_contact": each contact's own pair brackets its normal force."""
    g = Grasp(name, options)
    g.contacts = contacts
    faces = options[1]
    fns = [rng.uniform(0.5, 2.0) for _ in contacts]
    forces = [interior_force(rng, unit(n), mu, faces, fn) for (_, n, _, mu), fn in zip(contacts, fns)]
    g.cases = [Case(case_name, wrench_balanced_by(contacts, forces))]
    if limits == "uniform":
        g.limits = (0.9 * min(fns), 1.1 * max(fns))
    elif limits == "per_contact":
        g.limits = ([0.9 * fn for fn in fns], [1.1 * fn if i % 2 == 0 else math.inf for i, fn in enumerate(fns)])
    return g


def random_grasps():
    rng = random.Random(20240531)
    grasps = []
    for n in (2, 3):
        for faces in (3, 4, 5):
            for model in (OUTER, INNER):
                for limits in (None, "uniform" if faces != 5 else "per_contact"):
                    name = f"random_n{n}_m{faces}_{'outer' if model == OUTER else 'inner'}"
                    name += f"_limits_{limits}" if limits else ""
                    contacts = random_contacts(rng, n)
                    grasps.append(feasible_grasp(rng, name, contacts, (model, faces, EXACT), limits))
    for n in (2, 3, 4):
        for limits in (None, "uniform" if n != 4 else "per_contact"):
            name = f"random_n{n}_cone" + (f"_limits_{limits}" if limits else "")
            grasps.append(feasible_grasp(rng, name, random_contacts(rng, n), (CONE, 12, EXACT), limits))
    return grasps


# --- Infeasible and rank-deficient grasps ----------------------------------------------------


def fmax_too_small(rng, index):
    """Net force |w_f| above what n contacts can push within fmax: every contact force has
    magnitude at most fmax sqrt(1 + (mu / cos(pi/m))^2) (the outer pyramid's edge)."""
    contacts = random_contacts(rng, 3)
    faces = 4
    g = feasible_grasp(rng, f"fmax_too_small_{index}", contacts, (OUTER, faces, EXACT), case_name="too_heavy")
    reach = max(math.sqrt(1.0 + (mu / math.cos(math.pi / faces)) ** 2) for _, _, _, mu in contacts)
    w = g.cases[0].wrench
    g.limits = (0.0, 0.9 * math.sqrt(dot(w[:3], w[:3])) / (3 * reach))
    g.cases[0].status = "infeasible"
    return g


TABLE = [
    ([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, 0.0], 0.5),
    ([1.0, 0.0, 0.0], [0.0, 0.0, 2.0], [1.0, 1.0, 0.0], 0.5),
    ([0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, -2.0, 0.5], 0.5),
]


def table_grasp(rng):
    """An object resting on three points of a table (normals +z): gravity is held, a pull up
    (w_z > 0 needs sum fz < 0) is not."""
    g = feasible_grasp(rng, "table", TABLE, (OUTER, 4, EXACT), case_name="weight")
    g.cases.append(Case("lift", [0.1, 0.0, 1.0, 0.0, 0.0, 0.0], status="infeasible"))
    return g


def line_grasp(rng, name, contacts, axis):
    """Contacts on one line through the origin: G has rank 5 (no torque about the line). A wrench
    made by contact forces lies in range(G); a torque about the line does not."""
    g = feasible_grasp(rng, name, contacts, (OUTER, 5, EXACT), case_name="in_range")
    g.cases.append(Case("out_of_range", [0.0, 0.0, -1.0] + scale(0.5, axis), status="infeasible"))
    return g


TWO_FINGERS = [
    ([-1.0, 0.0, 0.0], [1.0, 0.1, 0.0], [0.0, 0.0, 0.0], 0.6),
    ([1.0, 0.0, 0.0], [-1.0, 0.0, 0.2], [0.0, 1.0, 0.0], 0.6),
]

COLLINEAR = [
    ([-1.0, 0.0, 0.0], [0.8, 0.5, 0.3], [0.0, 0.0, 0.0], 0.5),
    ([0.3, 0.0, 0.0], [0.0, -1.0, 0.2], [1.0, 0.0, 0.0], 0.7),
    ([1.0, 0.0, 0.0], [-0.7, 0.3, -0.6], [0.0, 0.0, 1.0], 0.4),
]

# Normals along axes and diagonals with zero tangents: the library's automatic tangent (least
# aligned axis, lowest index on ties) on its tie cases; skewed tangents for Gram-Schmidt.
AUTO_TANGENTS = [
    ([0.0, 0.0, -1.0], [0.0, 0.0, 2.0], [0.0, 0.0, 0.0], 0.5),
    ([-1.0, 0.0, 0.0], [3.0, 0.0, 0.0], [0.0, 0.0, 0.0], 0.5),
    ([0.6, 0.6, 0.6], [-1.0, -1.0, -1.0], [0.0, 0.0, 0.0], 0.5),
    ([0.0, 0.8, 0.6], [0.0, -1.0, -1.0], [1.0, 1.0, 5.0], 0.5),
]


def special_grasps():
    rng = random.Random(7)
    grasps = [fmax_too_small(rng, i) for i in range(3)]
    grasps.append(table_grasp(rng))
    grasps.append(line_grasp(rng, "two_fingers", TWO_FINGERS, [1.0, 0.0, 0.0]))
    grasps.append(line_grasp(rng, "collinear", COLLINEAR, [1.0, 0.0, 0.0]))
    grasps.append(feasible_grasp(rng, "auto_tangents", AUTO_TANGENTS, (INNER, 4, EXACT), "uniform"))
    return grasps


PALMS = [
    ("palm_n3_outer_m6", 3, (OUTER, 6, EXACT), None),
    ("palm_n4_inner_m4_limits_uniform", 4, (INNER, 4, EXACT), "uniform"),
    ("palm_n5_cone", 5, (CONE, 12, EXACT), None),
    ("palm_n4_cone_limits_per_contact", 4, (CONE, 12, EXACT), "per_contact"),
]


def palm_grasp(rng, name, count, options, limits):
    """Contacts on the plane z = 0 with normals within about 10 degrees of +z, and wrenches
    w = -G G^T y for y = [F; tau], F mostly along +z and tau small: the forces G^T y (at contact i
    the object-frame force F + tau x p_i) lie in range(G^T), so they are f_p, and inside the
    model, so they are the optimum (prove_forces checks both)."""
    g = Grasp(name, options)
    g.contacts = []
    for i in range(count):
        phi = 2.0 * math.pi * (i + rng.uniform(0.0, 0.5)) / count
        r = rng.uniform(0.3, 1.0)
        p = [r * math.cos(phi), r * math.sin(phi), 0.0]
        n = unit([0.1 * rng.gauss(0.0, 1.0), 0.1 * rng.gauss(0.0, 1.0), 1.0])
        t = [0.0, 0.0, 0.0] if i % 2 == 0 else [rng.gauss(0.0, 1.0) for _ in range(3)]
        g.contacts.append((p, n, t, rng.uniform(0.6, 1.0)))
    fns = []
    for k in range(2):
        force = [rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), rng.uniform(1.0, 2.0)]
        tau = [rng.uniform(-0.05, 0.05) for _ in range(3)]
        object_forces = [[force[j] + cross(tau, p)[j] for j in range(3)] for p, _, _, _ in g.contacts]
        g.cases.append(Case(f"push_{k}", wrench_balanced_by(g.contacts, object_forces)))
        fns.append([dot(f, unit(n)) for f, (_, n, _, _) in zip(object_forces, g.contacts)])
    lo = [0.5 * min(column) for column in zip(*fns)]
    hi = [2.0 * max(column) for column in zip(*fns)]
    if limits == "uniform":
        g.limits = (min(lo), max(hi))
    elif limits == "per_contact":
        g.limits = (lo, hi)
    return g


def palm_grasps():
    rng = random.Random(11)
    return [palm_grasp(rng, *palm) for palm in PALMS]


# --- Soft fingers, frictionless contacts and mixed grasps (docs/design.md section 8) ---------

PINCH_MU = 0.5
PINCH_GAMMA = 0.02
PINCH = [
    ([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], PINCH_MU),
    ([1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], PINCH_MU),
]


def pinch_twist(name, moment):
    """A moment T about the fingers' axis x, nothing else: the closed form fn = |T| / (2 gamma) and
    tau = T / 2 per finger (finger 0's normal is +x, finger 1's -x, so their tau have opposite
    signs), no tangential force; ||f|| counts tau' = mu tau / gamma."""
    fn = abs(moment) / (2.0 * PINCH_GAMMA)
    case = Case(name, [0.0, 0.0, 0.0, moment, 0.0, 0.0])
    case.forces = [fn, 0.0, 0.0, -moment / 2.0, fn, 0.0, 0.0, moment / 2.0]
    tau_scaled = PINCH_MU * (moment / 2.0) / PINCH_GAMMA
    case.norm = (math.sqrt(2.0 * (fn * fn + tau_scaled * tau_scaled)), FORCE_TOLERANCE)
    return case


def soft_pinches():
    """Two soft fingers on the x axis. Exact cone and outer pyramid (its pure-torsion faces are
    exact, so a pure twist has the elliptic optimum): the twist's closed form. With a squeeze
    limited to F = fmax, a twist up to 2 gamma F is held and one above it is not."""
    grasps = []
    for model, faces, label in ((CONE, 12, "cone"), (OUTER, 12, "outer_m12")):
        g = Grasp(f"soft_pinch_{label}", (model, faces, EXACT))
        g.contacts = [(list(p), list(n), list(t), mu) for p, n, t, mu in PINCH]
        g.models = [soft(PINCH_GAMMA)] * 2
        g.cases = [pinch_twist("twist", 0.03), pinch_twist("twist_back", -0.01)]
        grasps.append(g)
    fmax = 1.5
    limited = Grasp("soft_pinch_cone_limits_uniform", (CONE, 12, EXACT))
    limited.contacts = [(list(p), list(n), list(t), mu) for p, n, t, mu in PINCH]
    limited.models = [soft(PINCH_GAMMA)] * 2
    limited.limits = (0.0, fmax)
    limited.cases = [
        pinch_twist("below_moment_limit", 0.99 * 2.0 * PINCH_GAMMA * fmax),
        Case("above_moment_limit", [0.0, 0.0, 0.0, 1.01 * 2.0 * PINCH_GAMMA * fmax, 0.0, 0.0], status="infeasible"),
    ]
    grasps.append(limited)
    return grasps


def interior_contact_wrench(rng, contact, model, faces, fn):
    """Object-frame force and moment of a contact's local force strictly inside its model: hard as
    interior_force; soft with ||(ft1, ft2, tau')|| < 0.95 mu fn (inside the elliptic set and the
    outer pyramid); frictionless the push fn n."""
    p, normal, _, mu = contact
    n = unit(normal)
    if model[0] == "hard":
        return interior_force(rng, n, mu, faces, fn), [0.0, 0.0, 0.0]
    if model[0] == "frictionless":
        return scale(fn, n), [0.0, 0.0, 0.0]
    u, v = tangent_basis(n)
    direction = random_unit(rng)
    r = rng.uniform(0.0, 0.95) * mu * fn
    force = [fn * n[k] + r * (direction[0] * u[k] + direction[1] * v[k]) for k in range(3)]
    tau = r * direction[2] * model[1] / mu
    return force, scale(tau, n)


def held_wrench(contacts, forces, moments):
    """w = -sum_i [F_i; p_i x F_i + M_i]: the wrench the contact forces and moments hold."""
    w = wrench_balanced_by(contacts, forces)
    for k in range(3):
        w[3 + k] -= sum(m[k] for m in moments)
    return w


def mixed_grasp(rng, name, count, models, options, limits=None):
    """Random contacts of the given models holding one wrench by interior forces (and, for
    limits "uniform", limits bracketing those normal forces)."""
    g = Grasp(name, options)
    g.contacts = random_contacts(rng, count)
    g.models = models
    fns = [rng.uniform(0.5, 2.0) for _ in g.contacts]
    wrenches = [interior_contact_wrench(rng, c, m, options[1], fn) for c, m, fn in zip(g.contacts, models, fns)]
    g.cases = [Case("held", held_wrench(g.contacts, [f for f, _ in wrenches], [m for _, m in wrenches]))]
    if limits == "uniform":
        g.limits = (0.9 * min(fns), 1.1 * max(fns))
    return g


def mixed_grasps():
    rng = random.Random(14)
    gamma = lambda: soft(rng.uniform(0.02, 0.2))  # noqa: E731
    kinds = [HARD, FRICTIONLESS, None]  # None: a soft finger with its own torsion
    grasps = []
    for count in (3, 4, 5):
        for model, label in ((OUTER, "outer_m12"), (CONE, "cone")):
            for limits in (None, "uniform"):
                models = [kinds[(i + count) % 3] or gamma() for i in range(count)]
                name = f"mixed_n{count}_{label}" + (f"_limits_{limits}" if limits else "")
                grasps.append(mixed_grasp(rng, name, count, models, (model, 12, EXACT), limits))
    for model, label in ((OUTER, "outer_m8"), (CONE, "cone")):
        name = f"soft_n3_{label}"
        grasps.append(mixed_grasp(rng, name, 3, [gamma() for _ in range(3)], (model, 8 if model == OUTER else 12, EXACT)))
    # The same mixed grasp given by its grasp matrix (torsion columns [0; n], one column for a
    # frictionless contact) with models; a frictionless contact's friction entry is not read.
    source = mixed_grasp(rng, "mixed_n4_matrix_outer_m12", 4, [soft(0.05), HARD, FRICTIONLESS, soft(0.1)], (OUTER, 12, EXACT))
    matrix = Grasp(source.name, source.options)
    matrix.columns = source.grasp_columns()
    matrix.friction = [c[3] for c in source.contacts]
    matrix.models = source.models
    matrix.cases = source.cases
    grasps.append(matrix)
    return grasps


FRICTIONLESS_TABLE = [
    ([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, 0.0], 0.5),
    ([1.0, 0.0, 0.0], [0.0, 0.0, 2.0], [0.0, 0.0, 0.0], 0.5),
    ([0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, 0.0], 0.5),
    ([1.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, 0.0], 0.5),
]


def frictionless_grasps():
    """Frictionless contacts hold w iff -w is in the cone of their wrenches (n_i, p_i x n_i). On
    a table (normals +z): a weight over the support held; a pull up, a sideways push and a weight
    outside the support are not. A frictionless box (normals +-x, +-y, +z at the faces' centres)
    holds a weight and a sideways push, not a twist about z (every wrench has zero z-moment)."""
    table = Grasp("frictionless_table", (OUTER, 12, EXACT))
    table.contacts = FRICTIONLESS_TABLE
    table.models = [FRICTIONLESS] * 4
    table.cases = [
        Case("weight", [0.0, 0.0, -2.0, -0.6, 1.0, 0.0]),  # weight 2 at (0.5, 0.3)
        Case("lift", [0.0, 0.0, 1.0, 0.0, 0.0, 0.0], status="infeasible"),
        Case("sideways", [0.1, 0.0, -1.0, 0.0, 0.0, 0.0], status="infeasible"),
        Case("off_support", [0.0, 0.0, -1.0, 0.0, -2.0, 0.0], status="infeasible"),  # weight 1 at (-2, 0)
    ]
    box = Grasp("frictionless_box_limits_uniform", (CONE, 12, EXACT))
    box.contacts = [
        ([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0], 0.5),
        ([1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 0.0], 0.5),
        ([0.0, -1.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 0.0], 0.5),
        ([0.0, 1.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 0.0], 0.5),
        ([0.0, 0.0, -1.0], [0.0, 0.0, 1.0], [0.0, 0.0, 0.0], 0.5),
    ]
    box.models = [FRICTIONLESS] * 5
    box.limits = (0.2, 3.0)
    box.cases = [
        Case("weight", [0.0, 0.0, -1.0, 0.0, 0.0, 0.0]),
        Case("push", [0.5, -0.3, -1.0, 0.0, 0.0, 0.0]),
        Case("twist", [0.0, 0.0, -1.0, 0.0, 0.0, 0.1], status="infeasible"),
    ]
    return [table, box]


def dumps(value, indent=0):
    """JSON with objects and lists of objects one entry a line, lists of numbers on one line.
    allow_nan=False: JSON has no infinity (unbounded limits are written null)."""
    pad = "  " * (indent + 1)
    if isinstance(value, dict):
        items = [f"{pad}{json.dumps(k)}: {dumps(v, indent + 1)}" for k, v in value.items()]
        return "{\n" + ",\n".join(items) + "\n" + "  " * indent + "}"
    if isinstance(value, list) and any(isinstance(v, dict) for v in value):
        return "[\n" + ",\n".join(pad + dumps(v, indent + 1) for v in value) + "\n" + "  " * indent + "]"
    return json.dumps(value, allow_nan=False)


def render():
    palms = palm_grasps()
    grasps = report_grasps() + random_grasps() + special_grasps() + palms
    grasps += soft_pinches() + mixed_grasps() + frictionless_grasps()
    names = [g.name for g in grasps]
    assert len(set(names)) == len(names), "grasp names must be unique"
    for g in grasps:
        case_names = [c.name for c in g.cases]
        assert len(set(case_names)) == len(case_names), f"{g.name}: case names must be unique"
        g.prove_forces()
    assert all(c.forces is not None for g in palms for c in g.cases), "f_p must be the palms' optimum"
    document = {
        "format": "graspforce-grasps",
        "version": 1,
        "description": "graspforce test vectors: generated by tests/data/make_vectors.py, do not edit by hand",
        "grasps": [g.json() for g in grasps],
    }
    return dumps(document) + "\n"


def main():
    path = Path(__file__).with_name("vectors.json")
    text = render()
    if "--check" in sys.argv[1:]:
        if path.read_text() != text:
            print(f"{path} is stale: run {Path(__file__).name}", file=sys.stderr)
            return 1
        return 0
    path.write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
