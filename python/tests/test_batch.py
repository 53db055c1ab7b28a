"""Batch solving from Python: `Solver.solve_sequence` equals a loop of single solves with its reset
rule, `Batch.solve` equals a new `Solver` per grasp, bit for bit, on 1 and 2 threads; arrays are
checked before any C call, the library's refusals raise, each grasp's outcome is its status."""

import ctypes
import math

import numpy as np
import pytest

import graspforce as gf
from graspforce import _capi
from paper import EX1, EX2, FRICTION, NORMALS, POSITIONS, TANGENTS, solver

LIMITED = gf.options(max_normal_force=10.0)


def bits(a):
    """The bit patterns of a float64 array (NaN blocks compare equal to NaN blocks)."""
    return np.ascontiguousarray(a, dtype=np.float64).view(np.uint64)


def held(s):
    """What a caller solving one wrench keeps: the held forces, NaN when none are held."""
    try:
        return s.forces(last_iterate=True)
    except gf.GraspforceError:
        return np.full(int(s.offsets[-1]), np.nan)


def test_a_sequence_equals_the_loop_of_single_solves():
    angles = [2 * math.pi * k / 40 for k in range(40)]
    wrenches = np.array([[math.cos(a), math.sin(a), 0, 0, 0, 0] for a in angles])
    wrenches[17] = [1e3, 0, 0, 0, 0, 0]  # beyond three contacts of fmax = 10: infeasible
    seq, one = solver(LIMITED), solver(LIMITED)
    forces, reports = seq.solve_sequence(wrenches)
    assert forces.shape == (40, 9) and len(reports) == 40
    for k, w in enumerate(wrenches):
        one.set_wrench(w)
        r = one.solve()
        if r.status != gf.Status.OK:
            one.reset_warm_start()
        assert reports[k] == r, k
        assert np.array_equal(bits(forces[k]), bits(held(one))), k
    assert reports[17].status == gf.Status.INFEASIBLE and np.isnan(forces[17]).all()
    assert "wrench 17: infeasible" in gf._capi.lib.gf_solver_last_error(seq._handle).decode()
    assert seq.report() == one.report()
    with pytest.raises(ValueError, match="wrenches"):
        seq.solve_sequence([[0, 0, -1, 0, 0]])
    with pytest.raises(ValueError, match="wrenches"):
        seq.solve_sequence([[0, 0, math.nan, 0, 0, 0]])


def grasps():
    """Four grasps: the report's under EX1 and EX2, two opposed fingers under a torque about the
    line between them (infeasible), and one with a zero normal (refused)."""
    two_p = np.array([[0, 0.05, 0], [0, -0.05, 0]])
    two_n = np.array([[0, -1.0, 0], [0, 1.0, 0]])
    bad_n = NORMALS.copy()
    bad_n[1] = 0.0
    positions = np.vstack([POSITIONS, POSITIONS, two_p, POSITIONS])
    normals = np.vstack([NORMALS, NORMALS, two_n, bad_n])
    tangents = np.vstack([TANGENTS, TANGENTS, np.zeros((2, 3)), TANGENTS])
    offsets = np.array([0, 3, 6, 8, 11])
    wrenches = np.array([EX1, EX2, [0, 0, 0, 0, 1, 0], EX1])
    return offsets, wrenches, positions, normals, tangents


@pytest.mark.parametrize("threads", [1, 2])
def test_a_batch_equals_a_new_solver_per_grasp(threads):
    offsets, wrenches, positions, normals, tangents = grasps()
    with gf.Batch(threads) as batch:
        assert batch.num_threads == threads
        result = batch.solve(offsets, wrenches, positions, normals, tangents, FRICTION)
        assert list(result.statuses) == [gf.Status.OK, gf.Status.OK, gf.Status.INFEASIBLE, gf.Status.INVALID_ARGUMENT]
        assert batch.last_error().startswith("grasp 2: infeasible")
    for g in range(4):
        a, b = offsets[g], offsets[g + 1]
        block = result.forces[3 * a : 3 * b]
        try:
            s = gf.Solver.from_contacts(positions[a:b], normals[a:b], tangents[a:b], FRICTION)
        except gf.GraspforceError as e:
            assert e.status == gf.Status.INVALID_ARGUMENT
            assert result.reports[g].status == gf.Status.NOT_SOLVED and np.isnan(block).all()
            continue
        s.set_wrench(wrenches[g])
        assert result.reports[g] == s.solve(), g
        assert np.array_equal(bits(block), bits(held(s))), g


def test_batch_arguments_are_checked():
    offsets, wrenches, positions, normals, tangents = grasps()
    with gf.Batch(1) as batch:
        with pytest.raises(ValueError, match="wrenches"):
            batch.solve(offsets, wrenches[:3], positions, normals)
        with pytest.raises(ValueError, match="offsets"):
            batch.solve(offsets.astype(float), wrenches, positions, normals)
        with pytest.raises(ValueError, match="offsets"):
            batch.solve(-offsets, wrenches, positions, normals)
        with pytest.raises(ValueError, match="normals"):
            batch.solve(offsets, wrenches, positions, normals[:5])
        bad = positions.copy()
        bad[4, 1] = math.inf
        with pytest.raises(ValueError, match="positions"):
            batch.solve(offsets, wrenches, bad, normals)
        with pytest.raises(gf.GraspforceError, match=r"offsets\[4\] = 10") as e:
            batch.solve([0, 3, 6, 8, 10], wrenches, positions, normals)
        assert e.value.status == gf.Status.INVALID_ARGUMENT
        empty = batch.solve([0], np.zeros((0, 6)), np.zeros((0, 3)), np.zeros((0, 3)))
        assert empty.forces.shape == (0,) and empty.reports == [] and empty.statuses.shape == (0,)
    with pytest.raises(gf.GraspforceError, match="num_threads = 257"):
        gf.Batch(257)
    batch.close()
    with pytest.raises(gf.GraspforceError) as e:
        batch.num_threads
    assert e.value.status == gf.Status.NULL_POINTER


def test_the_library_runs_without_the_gil():
    # ctypes releases the GIL around calls of a CDLL's functions, never of a PyDLL's (a subclass).
    assert isinstance(_capi.lib, ctypes.CDLL) and not isinstance(_capi.lib, ctypes.PyDLL)
