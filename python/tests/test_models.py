"""Contact models from Python: a mixed grasp (soft fingers, a frictionless palm, a hard contact)
gives the C ABI's results bit for bit; offsets, num_forces and the array lengths follow the
models; pickling keeps them; `Batch.solve(models=...)` equals a new `Solver` per grasp on 1 and
2 threads; every bad model argument raises before any C call."""

import ctypes
import gc
import math
import pickle

import numpy as np
import pytest

import graspforce as gf
from graspforce import _capi
from test_batch import bits, held
from paper import example
from test_bounds import Spy

CONE = gf.options(friction_model=gf.FrictionModel.EXACT_CONE)
SOFT = gf.Model.soft(0.01)
PALM = gf.Model.frictionless()
HARD = gf.Model.hard()

# Two soft fingers on the y axis, a frictionless palm and a hard thumb.
POSITIONS = np.array([[0, 0.05, 0], [0, -0.05, 0], [0.05, 0, 0], [-0.03, 0, 0.04]])
NORMALS = np.array([[0, -1.0, 0], [0, 1.0, 0], [-1.0, 0, 0], [0.6, 0, -0.8]])
MODELS = [SOFT, SOFT, PALM, HARD]
WRENCH = [0.1, 0.2, -1.0, 0.01, 0.02, -0.005]


def mixed(options=CONE, models=MODELS):
    return gf.Solver.from_contacts(POSITIONS, NORMALS, None, 0.5, options, models)


def test_a_mixed_grasp_equals_the_c_abi_bit_for_bit():
    s = mixed()
    s.set_wrench(WRENCH)
    report = s.solve()
    assert report.status == gf.Status.OK
    # The same grasp through the raw C functions.
    contacts = (_capi.GfContact * 4)(
        *[_capi.GfContact(_capi._Vec3(*p), _capi._Vec3(*n), _capi._Vec3(0, 0, 0), 0.5) for p, n in zip(POSITIONS, NORMALS)]
    )
    models = (_capi.GfContactModel * 4)(
        _capi.GfContactModel(1, 0.01), _capi.GfContactModel(1, 0.01), _capi.GfContactModel(2, 0), _capi.GfContactModel(0, 0)
    )
    options = CONE._to_c()
    handle = _capi.Handle()
    lib = _capi.lib
    assert lib.gf_solver_create_with_models(contacts, models, 4, ctypes.byref(options), ctypes.byref(handle)) == 0
    try:
        wrench = (ctypes.c_double * 6)(*WRENCH)
        c_report = _capi.GfReport()
        assert lib.gf_solver_set_wrench(handle, wrench) == 0
        assert lib.gf_solver_solve(handle, ctypes.byref(c_report)) == 0
        n = ctypes.c_size_t()
        assert lib.gf_solver_num_forces(handle, ctypes.byref(n)) == 0 and n.value == 12
        forces = (ctypes.c_double * 12)()
        assert lib.gf_solver_forces(handle, forces, 12) == 0
    finally:
        lib.gf_solver_destroy(handle)
    assert report == gf.Solver._report(c_report)
    assert np.array_equal(bits(s.forces()), bits(np.array(forces[:])))


def test_offsets_and_lengths_follow_the_models():
    s = mixed()
    assert s.models == tuple(MODELS) and s.num_contacts == 4 and s.num_forces == 12
    assert list(s.offsets) == [0, 4, 8, 9, 12]
    assert s.grasp_matrix().shape == (6, 12)
    # The torsion columns are [0; n], the palm has its normal's column only.
    g = s.grasp_matrix()
    assert np.array_equal(g[:, 3], [0, 0, 0, 0, -1, 0]) and np.array_equal(g[:3, 8], [-1, 0, 0])
    s.set_wrench(WRENCH)
    s.solve()
    assert s.forces().shape == (12,) and s.object_forces().shape == (4, 3)
    assert s.evaluate(s.forces()).equilibrium_residual < 1e-12
    with pytest.raises(ValueError, match="forces"):
        s.evaluate(np.zeros(9))  # 3 per contact is not the layout
    forces, reports = s.solve_sequence([WRENCH, WRENCH])
    assert forces.shape == (2, 12) and [r.status for r in reports] == [gf.Status.OK] * 2
    # New geometry keeps the models.
    s.set_contacts(POSITIONS * 2, NORMALS)
    assert s.num_forces == 12 and s.solve().status == gf.Status.OK
    # All hard by default.
    hard = gf.Solver.from_contacts(POSITIONS, NORMALS)
    assert hard.models == (HARD,) * 4 and hard.num_forces == 12 and list(hard.offsets) == [0, 3, 6, 9, 12]


def test_a_grasp_matrix_with_models_solves_as_the_contacts_do():
    s = mixed()
    m = gf.Solver.from_grasp_matrix(s.grasp_matrix(), [0.5] * 4, CONE, MODELS)
    assert m.num_forces == 12 and m.models == tuple(MODELS)
    for solver in (s, m):
        solver.set_wrench(WRENCH)
        assert solver.solve().status == gf.Status.OK
    assert m.forces() == pytest.approx(s.forces(), rel=1e-9, abs=1e-12)
    with pytest.raises(ValueError, match="grasp_matrix"):
        gf.Solver.from_grasp_matrix(s.grasp_matrix()[:, :9], [0.5] * 4, CONE, MODELS)
    m.set_grasp_matrix(s.grasp_matrix(), [0.4] * 4)
    with pytest.raises(ValueError, match="grasp_matrix"):
        m.set_grasp_matrix(s.grasp_matrix()[:, :9], [0.4] * 4)


def test_pickling_keeps_the_models():
    for s in (mixed(), gf.Solver.from_grasp_matrix(mixed().grasp_matrix(), [0.5] * 4, CONE, MODELS)):
        s.set_wrench(WRENCH)
        copy = pickle.loads(pickle.dumps(s))
        assert copy.models == s.models and copy.num_forces == 12
        assert copy.solve() == s.solve()
        assert np.array_equal(bits(copy.forces()), bits(s.forces()))


def candidates(count, seed):
    """The Dask example's seeded candidates (2 to 6 contacts, hard, soft or frictionless)."""
    c = example("dask_candidates").candidates(count, seed)
    return c.offsets, c.wrenches, c.positions, c.normals, c.friction, c.models


def one_by_one(offsets, wrenches, positions, normals, friction, models, options):
    """Each grasp by a new Solver: its forces as a batch lays them out (NaN when none are held),
    its reports and statuses."""
    forces, reports, statuses = [], [], []
    for g in range(len(wrenches)):
        a, b = offsets[g], offsets[g + 1]
        s = gf.Solver.from_contacts(positions[a:b], normals[a:b], None, friction[a:b], options, models[a:b])
        s.set_wrench(wrenches[g])
        reports.append(s.solve())
        statuses.append(reports[-1].status)
        forces.append(held(s))
    return np.concatenate(forces), reports, statuses


@pytest.mark.parametrize("threads", [1, 2])
@pytest.mark.parametrize("options", [gf.options(max_normal_force=10.0), CONE], ids=["pyramid", "cone"])
def test_a_mixed_batch_equals_a_new_solver_per_grasp(threads, options):
    offsets, wrenches, positions, normals, friction, models = candidates(300, 17)
    forces, reports, statuses = one_by_one(offsets, wrenches, positions, normals, friction, models, options)
    assert statuses.count(gf.Status.OK) >= 30 and statuses.count(gf.Status.INFEASIBLE) >= 30
    with gf.Batch(threads, options) as batch:
        result = batch.solve(offsets, wrenches, positions, normals, None, friction, models)
    assert np.array_equal(bits(result.forces), bits(forces))
    assert result.reports == reports and list(result.statuses) == statuses
    components = np.array([m.components for m in models])
    expected = [int(components[: offsets[g]].sum()) for g in range(len(offsets))]
    assert list(result.force_offsets) == expected == list(gf.force_offsets(models, offsets))


def test_batch_models_and_offsets_are_checked():
    offsets, wrenches, positions, normals, friction, models = candidates(4, 3)
    with gf.Batch(1) as batch:
        result = batch.solve(offsets, wrenches, positions, normals, None, friction, models)
        assert len(result.force_offsets) == 5 and result.forces.shape == (result.force_offsets[-1],)
        # The library checks the offsets' values (with models, before the forces are sized).
        empty_grasp = offsets.copy()
        empty_grasp[1] = empty_grasp[2]
        for call in (
            lambda: batch.solve(empty_grasp, wrenches, positions, normals, None, friction, models),
            lambda: gf.force_offsets(models, empty_grasp),
        ):
            with pytest.raises(gf.GraspforceError, match="grasp 1 must have") as e:
                call()
            assert e.value.status == gf.Status.INVALID_ARGUMENT
        with pytest.raises(gf.GraspforceError, match=r"offsets\[4\]"):
            gf.force_offsets(models[:-1], offsets)
        empty = batch.solve([0], np.zeros((0, 6)), np.zeros((0, 3)), np.zeros((0, 3)), models=[])
        assert empty.forces.shape == (0,) and list(empty.force_offsets) == [0]
        with pytest.raises(ValueError, match=r"models: expected one Model per contact \(0\)"):
            batch.solve([0], np.zeros((0, 6)), np.zeros((0, 3)), np.zeros((0, 3)), models=[HARD])


def forced(kind=None, torsion=None):
    """A Model whose fields were changed after its checks (a frozen dataclass can be forced)."""
    m = gf.Model.soft(0.01)
    if kind is not None:
        object.__setattr__(m, "kind", kind)
    object.__setattr__(m, "torsion", torsion)
    return m


BAD_MODELS = [
    # (exception, words of the message, models)
    (ValueError, "expected one Model per contact (4), got 3", MODELS[:3]),
    (ValueError, "expected one Model per contact (4), got 5", MODELS + [HARD]),
    (TypeError, "a sequence of graspforce.Model, got str", "hard"),
    (TypeError, "a sequence of graspforce.Model, got Model", SOFT),
    (TypeError, "a sequence of graspforce.Model, got set", {SOFT}),
    (TypeError, "models[3]: expected a graspforce.Model, got str", MODELS[:3] + ["hard"]),
    (TypeError, "models[0]: expected a graspforce.Model, got dict", [{"kind": "hard"}] + MODELS[1:]),
    (ValueError, "models[1]: unknown contact model 'sticky'", [SOFT, forced("sticky", 0.01), PALM, HARD]),
    (ValueError, "models[1]: torsion is required", [SOFT, forced("soft", None), PALM, HARD]),
    (ValueError, "models[1]/torsion: expected a finite number", [SOFT, forced("soft", math.nan), PALM, HARD]),
    (ValueError, "models[1]/torsion: expected a finite number", [SOFT, forced("soft", math.inf), PALM, HARD]),
    (ValueError, "models[1]/torsion: must be > 0", [SOFT, forced("soft", -0.01), PALM, HARD]),
    (ValueError, "models[1]/torsion: must be > 0", [SOFT, forced("soft", 0.0), PALM, HARD]),
    (ValueError, "models[1]/torsion: expected a number", [SOFT, forced("soft", "0.01"), PALM, HARD]),
    (ValueError, "models[1]: torsion 1e+101 is above 1e+100", [SOFT, gf.Model.soft(1e101), PALM, HARD]),
    (ValueError, "models[2]: torsion is undefined for a frictionless contact", [SOFT, SOFT, forced("frictionless", 0.1), HARD]),
]


@pytest.mark.parametrize("error, words, models", BAD_MODELS, ids=[b[1] for b in BAD_MODELS])
def test_bad_models_raise_before_any_c_call(monkeypatch, error, words, models):
    g = mixed().grasp_matrix()
    batch = gf.Batch(1)
    calls = [
        lambda: gf.Solver.from_contacts(POSITIONS, NORMALS, None, 0.5, CONE, models),
        lambda: gf.Solver.from_grasp_matrix(g, [0.5] * 4, CONE, models),
        lambda: batch.solve([0, 4], [WRENCH], POSITIONS, NORMALS, None, 0.5, models),
    ]
    spy = Spy(_capi.lib)
    monkeypatch.setattr(_capi, "lib", spy)
    # Handles of earlier tests that the cycle collector frees would call their destroy function
    # while the spy listens: collect them first and keep the collector off meanwhile.
    gc.collect()
    gc.disable()
    try:
        for call in calls:
            with pytest.raises(error) as caught:
                call()
            assert words in str(caught.value)
    finally:
        gc.enable()
    assert spy.calls == [], "no C function was called"
    monkeypatch.undo()
    batch.close()
