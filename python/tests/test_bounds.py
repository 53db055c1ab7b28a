"""Every array and option argument is checked before any C call: a wrong shape or length, a dtype
that is not real numbers, NaN (or an infinity where the C API needs a finite value) raises
ValueError or TypeError naming the argument, C is not called, and the handle keeps its solution.
Non-contiguous and non-float64 arrays that hold the right values give the same results."""

import gc
import math

import numpy as np
import pytest

import graspforce as gf
from graspforce import _capi
from paper import EX1, EX2, NORMALS, POSITIONS, TANGENTS, solved, solver

N = 3


class Spy:
    """Stands in for the loaded library and records every C function looked up."""

    def __init__(self, lib):
        self.lib = lib
        self.calls = []

    def __getattr__(self, name):
        self.calls.append(name)
        return getattr(self.lib, name)


@pytest.fixture
def spied(monkeypatch):
    s, _ = solved(EX1)
    spy = Spy(_capi.lib)
    monkeypatch.setattr(_capi, "lib", spy)
    return s, spy


G = solver().grasp_matrix()
MU = [0.3] * N

BAD_CALLS = [
    # (argument named in the message, exception, call on the solver s)
    ("wrench", ValueError, lambda s: s.set_wrench([0.0, 0.0, -1.0])),
    ("wrench", ValueError, lambda s: s.set_wrench(EX1 + [0.0])),
    ("wrench", ValueError, lambda s: s.set_wrench(np.array(EX1).reshape(2, 3))),
    ("wrench", ValueError, lambda s: s.set_wrench([math.nan] * 6)),
    ("wrench", ValueError, lambda s: s.set_wrench([0, 0, math.inf, 0, 0, 0])),
    ("wrench", TypeError, lambda s: s.set_wrench(["0"] * 6)),
    ("wrench", TypeError, lambda s: s.set_wrench(np.zeros(6, dtype=complex))),
    ("wrench", TypeError, lambda s: s.set_wrench([True] * 6)),
    ("wrench", TypeError, lambda s: s.set_wrench([None] * 6)),
    ("wrench", ValueError, lambda s: s.set_wrench(3.0)),
    ("wrench", ValueError, lambda s: s.set_wrench([[0.0, 0.0], [0.0]])),
    ("positions", ValueError, lambda s: s.set_contacts(POSITIONS[:2], NORMALS[:2])),
    ("normals", ValueError, lambda s: s.set_contacts(POSITIONS, NORMALS[:, :2])),
    ("tangents", ValueError, lambda s: s.set_contacts(POSITIONS, NORMALS, np.zeros((3, 4)))),
    ("friction", ValueError, lambda s: s.set_contacts(POSITIONS, NORMALS, TANGENTS, [0.3, 0.3])),
    ("friction", ValueError, lambda s: s.set_contacts(POSITIONS, NORMALS, TANGENTS, math.nan)),
    ("positions", ValueError, lambda s: s.set_contacts(np.where(POSITIONS == 0, math.nan, POSITIONS), NORMALS)),
    ("normals", TypeError, lambda s: s.set_contacts(POSITIONS, NORMALS.astype(str))),
    ("grasp_matrix", ValueError, lambda s: s.set_grasp_matrix(G[:, :-1], MU)),
    ("grasp_matrix", ValueError, lambda s: s.set_grasp_matrix(G.T, MU)),
    ("grasp_matrix", ValueError, lambda s: s.set_grasp_matrix(G.ravel(order="F"), MU)),
    ("friction", ValueError, lambda s: s.set_grasp_matrix(G, MU[:2])),
    ("min_forces", ValueError, lambda s: s.set_normal_force_limits([0.0] * 2, [math.inf] * N)),
    ("max_forces", ValueError, lambda s: s.set_normal_force_limits([0.0] * N, [math.inf] * 4)),
    ("min_forces", ValueError, lambda s: s.set_normal_force_limits(math.inf, math.inf)),
    ("max_forces", ValueError, lambda s: s.set_normal_force_limits(0.0, [1.0, math.nan, 1.0])),
    ("forces", ValueError, lambda s: s.evaluate([0.0] * 8)),
    ("forces", ValueError, lambda s: s.evaluate(np.zeros((3, 3)))),
    ("forces", ValueError, lambda s: s.evaluate([math.nan] * 9)),
    # Creation: n comes from positions (from_contacts) or friction (from_grasp_matrix).
    ("positions", ValueError, lambda s: gf.Solver.from_contacts(np.zeros((0, 3)), np.zeros((0, 3)))),
    ("positions", ValueError, lambda s: gf.Solver.from_contacts(np.zeros((257, 3)), np.ones((257, 3)))),
    ("positions", ValueError, lambda s: gf.Solver.from_contacts([0.0, 0.0, 0.0], [1.0, 0.0, 0.0])),
    ("positions", ValueError, lambda s: gf.Solver.from_contacts([[0.0, 0.0, 0.0], [1.0]], NORMALS[:2])),
    ("grasp_matrix", ValueError, lambda s: gf.Solver.from_grasp_matrix(G[:, :3], MU)),
    ("grasp_matrix", ValueError, lambda s: gf.Solver.from_grasp_matrix(G, MU + [0.3])),
    ("friction", ValueError, lambda s: gf.Solver.from_grasp_matrix(G, 0.3)),
    # Options: integers of the C struct are 32-bit unsigned, the others real numbers.
    ("method", ValueError, lambda s: solver(gf.options(method=2**32))),
    ("pyramid_faces", ValueError, lambda s: solver(gf.options(pyramid_faces=-1))),
    ("max_iterations", TypeError, lambda s: solver(gf.options(max_iterations=1.5))),
    ("tolerance", TypeError, lambda s: solver(gf.options(tolerance="1e-4"))),
    ("options", TypeError, lambda s: gf.options(frixion=0.5)),
    ("options", TypeError, lambda s: solver({"method": 1})),
]


@pytest.mark.parametrize("name, error, call", BAD_CALLS, ids=[f"{i}-{c[0]}" for i, c in enumerate(BAD_CALLS)])
def test_bad_arguments_raise_before_any_c_call(spied, name, error, call):
    s, spy = spied
    before = s.forces()
    # Solvers of earlier tests that the cycle collector frees would call gf_solver_destroy in the
    # middle of the call: collect them first and keep the collector off while the spy listens.
    gc.collect()
    gc.disable()
    spy.calls.clear()
    try:
        with pytest.raises(error) as caught:
            call(s)
    finally:
        gc.enable()
    assert str(caught.value).startswith(name + ": "), str(caught.value)
    assert spy.calls == [], "no C function was called"
    np.testing.assert_array_equal(s.forces(), before, "the handle keeps its solution")


def test_right_arguments_are_accepted():
    s, _ = solved(EX1)
    s.set_contacts(POSITIONS, NORMALS, TANGENTS, 0.3)
    s.set_grasp_matrix(s.grasp_matrix(), [0.3] * N)
    s.set_normal_force_limits(0.0, math.inf)
    s.set_normal_force_limits([0.0] * N, [math.inf] * N)
    s.set_wrench(EX1)
    assert s.solve().status == gf.Status.OK
    assert s.evaluate(s.forces()).equilibrium_residual <= 1e-12


def strided(a):
    """A non-contiguous view holding the values of a (every other element of a larger array)."""
    a = np.asarray(a, dtype=np.float64)
    big = np.zeros(a.shape[:-1] + (2 * a.shape[-1],))
    big[..., ::2] = a
    view = big[..., ::2]
    assert not view.flags.c_contiguous
    return view


def outcome(s):
    r = s.solve()
    return r.force_norm, r.iterations, s.forces()


def test_non_contiguous_and_other_dtypes_give_the_same_results():
    s = solver()
    s.set_wrench(EX2)
    expected = outcome(s)
    variants = [
        lambda: gf.Solver.from_contacts(strided(POSITIONS), strided(NORMALS), strided(TANGENTS), 0.3),
        lambda: gf.Solver.from_contacts(
            np.asfortranarray(POSITIONS), NORMALS.T.copy().T, TANGENTS[::-1][::-1], [0.3] * N
        ),
        lambda: gf.Solver.from_grasp_matrix(solver().grasp_matrix(), (0.3, 0.3, 0.3)),
        lambda: gf.Solver.from_grasp_matrix(np.ascontiguousarray(solver().grasp_matrix()), [0.3] * N),
        lambda: gf.Solver.from_grasp_matrix(strided(solver().grasp_matrix()), [0.3] * N),
    ]
    for make in variants:
        other = make()
        other.set_wrench(strided(EX2))
        norm, iterations, forces = outcome(other)
        assert (norm, iterations) == expected[:2]
        np.testing.assert_array_equal(forces, expected[2])
        assert other.evaluate(strided(forces)) == s.evaluate(forces)


def test_integer_and_float32_inputs_are_converted():
    s = solver()
    s.set_wrench(np.array([0, 0, -1, 0, 0, 0], dtype=np.int64))
    a = outcome(s)
    s.reset_warm_start()
    s.set_wrench(np.array(EX1, dtype=np.float32))
    b = outcome(s)
    assert a[0] == b[0]
    np.testing.assert_array_equal(a[2], b[2])


def test_the_library_refuses_what_only_it_checks():
    """Values inside the dtype and shape rules but outside the C domain reach C, which refuses
    them with its status and message (here a magnitude above 1e100 and a zero normal)."""
    s, _ = solved(EX1)
    with pytest.raises(gf.GraspforceError) as caught:
        s.set_wrench([0, 0, 1e101, 0, 0, 0])
    assert caught.value.status == gf.Status.INVALID_ARGUMENT
    with pytest.raises(gf.GraspforceError) as caught:
        s.set_contacts(POSITIONS, np.zeros((3, 3)))
    assert caught.value.status == gf.Status.INVALID_ARGUMENT
    assert s.solve().status == gf.Status.OK
