"""graspforce.grasps: the grasp format of docs/grasp-format.md read and written, every rule the
page states refused with a ValueError naming the grasp and the key."""

import copy
import json
import math

import numpy as np
import pytest

import graspforce as gf
from paper import FRICTION, NORMALS, POSITIONS, TANGENTS
from test_vectors import VECTORS

TEXT = VECTORS.read_text()


def test_vectors_round_trip_through_dumps():
    grasps = gf.loads(TEXT)
    again = gf.loads(gf.dumps(grasps))
    assert again == grasps
    # Equality is not vacuous: one changed number breaks it.
    changed = gf.loads(gf.dumps(grasps).replace("0.7265971404", "0.7265971405"))
    assert changed != grasps


def test_numbers_read_back_bit_for_bit():
    (matrix,) = [g for g in gf.loads(TEXT) if g.name == "report_grasp_matrix"]
    s3 = math.sqrt(3.0)
    assert matrix.grasp_matrix[0, 0] == -s3 / 2 and matrix.grasp_matrix[3, 2] == 1.5 * s3
    assert matrix.grasp_matrix.shape == (6, 9) and matrix.grasp_matrix[2, 5] == 1.0


def test_dump_and_load_a_file(tmp_path):
    grasps = gf.loads(TEXT)[:3]
    path = tmp_path / "grasps.json"
    gf.dump(grasps, path, description="three of the vectors")
    assert gf.load(path) == grasps
    assert json.loads(path.read_text())["description"] == "three of the vectors"


def paper_grasp(**changes):
    values = dict(
        name="paper",
        positions=POSITIONS,
        normals=NORMALS,
        tangents=TANGENTS,
        friction=[FRICTION] * 3,
        limits=gf.Limits(0.0, math.inf),
        options={"friction_model": gf.FrictionModel.EXACT_CONE},
        cases=[gf.Case("ex1", [0, 0, -1, 0, 0, 0], force_norm=2.5381675613, tolerance=1e-9)],
    )
    values.update(changes)
    return gf.Grasp(**values)


def test_a_grasp_built_in_python_is_written_and_solved():
    grasp = paper_grasp()
    document = json.loads(gf.dumps([grasp]))
    assert document["grasps"][0]["normal_force_limits"] == {"min": 0.0, "max": None}
    assert document["grasps"][0]["options"] == {"friction_model": "exact_cone"}
    (back,) = gf.loads(gf.dumps([grasp]))
    assert back == grasp
    with back.solver() as solver:
        case = back.case("ex1")
        solver.set_wrench(case.wrench)
        assert solver.solve().force_norm == pytest.approx(case.force_norm, abs=case.tolerance)


def test_uniform_limits_are_options_per_contact_limits_are_set_on_the_solver():
    uniform = paper_grasp(limits=gf.Limits(0.5, 2.0))
    assert (uniform.settings().min_normal_force, uniform.settings().max_normal_force) == (0.5, 2.0)
    per_contact = paper_grasp(limits=gf.Limits([1.5, 0.0, 1.5], [None, 3.0, math.inf]))
    assert per_contact.limits.per_contact and list(per_contact.limits.max) == [math.inf, 3.0, math.inf]
    assert per_contact.settings().min_normal_force == 0.0
    with per_contact.solver() as solver:
        solver.set_wrench([0, 0, -1, 0, 0, 0])
        assert solver.solve().status == gf.Status.OK
        fn = solver.forces()[solver.offsets[:-1]]
        assert fn[0] >= 1.5 - 1e-9 and fn[2] >= 1.5 - 1e-9 and fn[1] <= 3.0 + 1e-9
    with paper_grasp(limits=None).solver() as solver:
        solver.set_wrench([0, 0, -1, 0, 0, 0])
        solver.solve()
        assert solver.forces()[0] < 1.5 - 1e-3


def document(contact=None, grasp=None, case=None, top=None):
    """A valid one-grasp file with changes: None values delete a key."""
    doc = {
        "format": "graspforce-grasps",
        "version": 1,
        "grasps": [
            {
                "name": "g",
                "contacts": [{"position": [0, 0, 0], "normal": [0, 0, 1], "friction": 0.5}],
                "cases": [{"name": "c", "wrench": [0, 0, -1, 0, 0, 0], "expect": {"status": "optimal"}}],
            }
        ],
    }
    for target, changes in (
        (doc["grasps"][0]["contacts"][0], contact),
        (doc["grasps"][0], grasp),
        (doc["grasps"][0]["cases"][0], case),
        (doc, top),
    ):
        for key, value in (changes or {}).items():
            if value is None:
                target.pop(key, None)
            else:
                target[key] = value
    return json.dumps(doc)


def test_the_minimal_file_takes_the_defaults():
    (grasp,) = gf.loads(document())
    assert grasp.limits is None and grasp.options == {} and grasp.models == (gf.Model(),)
    assert list(grasp.tangents[0]) == [0.0, 0.0, 0.0]
    assert grasp.settings() == gf.options()
    (grasp,) = gf.loads(document(grasp={"normal_force_limits": {"max": None}}))
    assert grasp.limits == gf.Limits(0.0, math.inf) and grasp.settings().max_normal_force == math.inf
    (grasp,) = gf.loads(document(contact={"model": {"kind": "hard"}}))
    assert grasp.models == (gf.Model("hard"),)


MATRIX = {"contacts": None, "grasp_matrix": [[1, 0, 0, 0, 0, 0], [0, 1, 0, 0, 0, 0], [0, 0, 1, 0, 0, 0]], "friction": [0.5]}

BAD = [
    # (name, document, words the message must hold)
    ("format", document(top={"format": "graspforce"}), "file/format"),
    ("version", document(top={"version": 2}), "file/version"),
    ("version as bool", document(top={"version": True}), "file/version"),
    ("top-level key", document(top={"grasp": []}), "file/grasp: unknown key"),
    ("grasp key", document(grasp={"frixion": 0.5}), "g/frixion: unknown key"),
    ("contact key", document(contact={"frixion": 0.5}), "g/contacts/0/frixion: unknown key"),
    ("case key", document(case={"wrenches": []}), "g/c/wrenches: unknown key"),
    ("expect key", document(case={"expect": {"status": "optimal", "norm": 1}}), "g/c/expect/norm: unknown key"),
    ("option key", document(grasp={"options": {"faces": 4}}), "g/options/faces: unknown key"),
    ("limits key", document(grasp={"normal_force_limits": {"max": 1, "lo": 0}}), "g/normal_force_limits/lo"),
    ("no name", document(grasp={"name": None}), "grasps/0/name"),
    ("no cases", document(grasp={"cases": None}), "g/cases"),
    ("empty cases", document(grasp={"cases": []}), "g/cases"),
    ("both geometries", document(grasp={"grasp_matrix": MATRIX["grasp_matrix"]}), "g: exactly one"),
    ("no geometry", document(grasp={"contacts": None}), "g: exactly one"),
    ("no contacts", document(grasp={"contacts": []}), "g/contacts"),
    ("friction beside contacts", document(grasp={"friction": [0.5]}), "g/friction"),
    ("matrix without friction", document(grasp={**MATRIX, "friction": None}), "g/friction"),
    ("matrix columns", document(grasp={**MATRIX, "friction": [0.5, 0.5]}), "g/grasp_matrix"),
    ("matrix column length", document(grasp={**MATRIX, "grasp_matrix": [[1] * 5] * 3}), "g/grasp_matrix"),
    ("short position", document(contact={"position": [0, 0]}), "g/contacts/0/position"),
    ("string in a vector", document(contact={"normal": [0, 0, "1"]}), "g/contacts/0/normal"),
    ("bool as a number", document(contact={"friction": True}), "g/contacts/0/friction"),
    ("zero normal", document(contact={"normal": [0, 0, 0]}), "g/contacts/0/normal"),
    ("no friction", document(contact={"friction": None}), "g/contacts/0/friction"),
    ("negative friction", document(contact={"friction": -0.5}), "g/friction"),
    ("unknown model", document(contact={"model": {"kind": "sticky"}}), "g/contacts/0/model/kind"),
    ("torsion on hard", document(contact={"model": {"kind": "hard", "torsion": 0.1}}), "g/contacts/0/model/torsion"),
    ("soft without torsion", document(contact={"model": {"kind": "soft"}}), "torsion is required"),
    ("soft with a negative torsion", document(contact={"model": {"kind": "soft", "torsion": -1}}), "model/torsion"),
    ("model kind not a string", document(contact={"model": {"kind": ["hard"]}}), "g/contacts/0/model/kind"),
    ("soft in models, 3 columns", document(grasp={**MATRIX, "models": [{"kind": "soft", "torsion": 0.1}]}), "g/grasp_matrix"),
    ("models beside contacts", document(grasp={"models": [{"kind": "hard"}]}), "g/models"),
    ("max as a string", document(grasp={"normal_force_limits": {"max": "inf"}}), "g/normal_force_limits/max"),
    ("null min", document(grasp={"normal_force_limits": {"min": None}}), "g/normal_force_limits/min"),
    ("null min entry", document(grasp={"normal_force_limits": {"min": [None]}}), "g/normal_force_limits/min"),
    ("limits count", document(grasp={"normal_force_limits": {"min": [0.1, 0.2]}}), "g/normal_force_limits/min"),
    ("friction model", document(grasp={"options": {"friction_model": "cone"}}), "g/options/friction_model"),
    ("method", document(grasp={"options": {"method": "newton"}}), "g/options/method"),
    ("faces range", document(grasp={"options": {"pyramid_faces": 2}}), "g/options/pyramid_faces"),
    ("faces as float", document(grasp={"options": {"pyramid_faces": 12.0}}), "g/options/pyramid_faces"),
    ("iterations", document(grasp={"options": {"max_iterations": 0}}), "g/options/max_iterations"),
    ("short wrench", document(case={"wrench": [0] * 5}), "g/c/wrench"),
    ("status", document(case={"expect": {"status": "max_iterations"}}), "g/c/expect/status"),
    ("no status", document(case={"expect": {}}), "g/c/expect/status"),
    ("norm without tolerance", document(case={"expect": {"status": "optimal", "force_norm": 1}}), "g/c/expect/tolerance"),
    (
        "figures of an infeasible case",
        document(case={"expect": {"status": "infeasible", "force_norm": 1, "tolerance": 1e-9}}),
        "g/c/expect",
    ),
    (
        "forces length",
        document(case={"expect": {"status": "optimal", "forces": [1, 0], "tolerance": 1e-9}}),
        "g/c/expect/forces",
    ),
    ("Infinity token", document(grasp={"normal_force_limits": {"max": 1.5}}).replace("1.5", "Infinity"), "Infinity"),
    ("NaN token", document(contact={"friction": 0.5}).replace("0.5", "NaN"), "NaN"),
    ("overflowing number", document(contact={"friction": 0.5}).replace("0.5", "1e999"), "1e999"),
    ("duplicate key", document().replace('"version": 1', '"version": 1, "version": 1'), "'version' appears twice"),
]


@pytest.mark.parametrize("text, words", [b[1:] for b in BAD], ids=[b[0] for b in BAD])
def test_bad_files_raise_value_error_naming_grasp_and_key(text, words):
    with pytest.raises(ValueError) as caught:
        gf.loads(text)
    assert isinstance(caught.value, gf.GraspFormatError)
    assert words in str(caught.value)


def test_duplicate_names_are_refused():
    doc = json.loads(document())
    doc["grasps"].append(copy.deepcopy(doc["grasps"][0]))
    with pytest.raises(gf.GraspFormatError, match="file/grasps: two grasps named 'g'"):
        gf.loads(json.dumps(doc))
    doc["grasps"].pop()
    doc["grasps"][0]["cases"].append(copy.deepcopy(doc["grasps"][0]["cases"][0]))
    with pytest.raises(gf.GraspFormatError, match="g/cases: two cases named 'c'"):
        gf.loads(json.dumps(doc))


def test_non_finite_numbers_are_refused_on_write():
    (grasp,) = gf.loads(document())
    wrench = np.array([0, 0, -1, 0, 0, 0], dtype=float)
    with pytest.raises(gf.GraspFormatError, match="c/wrench: expected a finite number"):
        gf.Grasp(**{**grasp.__dict__, "cases": [gf.Case("c", np.where(wrench == -1, np.nan, wrench))]})
    # Values changed after construction (the arrays are the grasp's own) are caught by the writer.
    grasp.cases[0].wrench[2] = math.inf
    with pytest.raises(gf.GraspFormatError, match="g/c/wrench: inf cannot be written"):
        gf.dumps([grasp])
    with pytest.raises(gf.GraspFormatError, match="normal_force_limits/min"):
        paper_grasp(limits=gf.Limits(math.inf, math.inf))


def test_soft_and_frictionless_grasps_are_read_written_and_solved():
    """A soft pinch with a frictionless palm, from a file: the models survive the round trip and
    reach the solver, which holds a twist about the fingers' axis with the elliptic model's closed
    form (fn = T / (2 gamma), |tau| = T / 2 on each finger; the palm pushes nothing)."""
    pinch = {
        "name": "pinch",
        "contacts": [
            {"position": [0, 0.05, 0], "normal": [0, -1, 0], "friction": 0.5, "model": {"kind": "soft", "torsion": 0.01}},
            {"position": [0, -0.05, 0], "normal": [0, 1, 0], "friction": 0.5, "model": {"kind": "soft", "torsion": 0.01}},
            {"position": [0.05, 0, 0], "normal": [-1, 0, 0], "friction": 0.5, "model": {"kind": "frictionless"}},
        ],
        "options": {"friction_model": "exact_cone"},
        "cases": [{"name": "twist", "wrench": [0, 0, 0, 0, 0.2, 0], "expect": {"status": "optimal"}}],
    }
    [grasp] = gf.loads(json.dumps({"format": "graspforce-grasps", "version": 1, "grasps": [pinch]}))
    assert grasp.models == (gf.Model.soft(0.01), gf.Model.soft(0.01), gf.Model.frictionless())
    assert grasp.components == 9 and gf.loads(gf.dumps([grasp])) == [grasp]
    solver = grasp.solver()
    assert solver.models == grasp.models and solver.num_forces == 9
    assert list(solver.offsets) == [0, 4, 8, 9]
    solver.set_wrench(grasp.cases[0].wrench)
    assert solver.solve().status == gf.Status.OK
    f = solver.forces()
    assert f[[0, 4]] == pytest.approx([10.0, 10.0], rel=1e-9)
    assert abs(f[[3, 7]]) == pytest.approx([0.1, 0.1], rel=1e-9)
    assert f[8] == pytest.approx(0.0, abs=1e-9)
    # The same grasp as a raw grasp matrix with its models gives the same optimum.
    matrix = gf.Grasp(name="m", grasp_matrix=solver.grasp_matrix(), friction=grasp.friction,
                      models=grasp.models, options=grasp.options, cases=grasp.cases).solver()
    matrix.set_wrench(grasp.cases[0].wrench)
    assert matrix.solve().status == gf.Status.OK
    assert matrix.forces() == pytest.approx(f, rel=1e-9, abs=1e-12)


def test_a_frictionless_contact_may_omit_its_friction():
    pinch = {
        "name": "palm",
        "contacts": [
            {"position": [0, 0.05, 0], "normal": [0, -1, 0], "friction": 0.5},
            {"position": [0, -0.05, 0], "normal": [0, 1, 0], "friction": 0.5},
            {"position": [0, 0, 0.05], "normal": [0, 0, -1], "model": {"kind": "frictionless"}},
        ],
        "cases": [{"name": "press", "wrench": [0, 0, 1, 0, 0, 0], "expect": {"status": "optimal"}}],
    }
    text = json.dumps({"format": "graspforce-grasps", "version": 1, "grasps": [pinch]})
    [grasp] = gf.loads(text)
    assert grasp.friction[:2].tolist() == [0.5, 0.5] and math.isnan(grasp.friction[2])
    written = json.loads(gf.dumps([grasp]))["grasps"][0]["contacts"]
    assert "friction" not in written[2] and written[0]["friction"] == 0.5
    assert gf.loads(gf.dumps([grasp])) == [grasp]
    with grasp.solver() as solver:
        solver.set_wrench(grasp.cases[0].wrench)
        assert solver.solve().status == gf.Status.OK
        # The palm pushes p, each finger's friction carries t of the press with fn = t / mu = 2t
        # (squeezing each other): least p^2 + 2 (t^2 + 4 t^2) with p + 2t = 1 is t = 1/7, p = 5/7.
        assert solver.forces()[6] == pytest.approx(5 / 7, rel=1e-9)
    # A hard contact still needs one.
    del pinch["contacts"][0]["friction"]
    with pytest.raises(gf.GraspFormatError, match="contacts/0/friction: required for a hard contact"):
        gf.loads(json.dumps({"format": "graspforce-grasps", "version": 1, "grasps": [pinch]}))


def test_mixed_grasps_are_drawn(tmp_path):
    pytest.importorskip("matplotlib", reason="the pictures need matplotlib (the plot extra)")
    [grasp] = gf.loads(json.dumps({"format": "graspforce-grasps", "version": 1, "grasps": [{
        "name": "mixed",
        "contacts": [
            {"position": [0, 0.05, 0], "normal": [0, -1, 0], "friction": 0.5, "model": {"kind": "soft", "torsion": 0.01}},
            {"position": [0, -0.05, 0], "normal": [0, 1, 0], "friction": 0.5},
            {"position": [0, 0, 0.05], "normal": [0, 0, -1], "model": {"kind": "frictionless"}},
        ],
        "cases": [{"name": "press", "wrench": [0, 0, 1, 0, 0, 0], "expect": {"status": "optimal"}}],
    }]}))
    from graspforce.drawing import plot

    plot(grasp, grasp.cases[0], tmp_path / "mixed.svg")
    assert (tmp_path / "mixed.svg").stat().st_size > 1000


def test_models_are_checked():
    with pytest.raises(gf.GraspFormatError, match="unknown contact model"):
        gf.Model("sticky")
    with pytest.raises(gf.GraspFormatError, match="torsion is required"):
        gf.Model("soft")
    with pytest.raises(gf.GraspFormatError, match="model/torsion"):
        gf.Model.soft(0.0)
    assert [gf.Model.hard().components, gf.Model.soft(0.1).components, gf.Model.frictionless().components] == [3, 4, 1]
