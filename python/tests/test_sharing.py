"""A Solver shared by threads (its lock) and sent to worker processes (pickled by its inputs)."""

import math
import pickle
import threading
from concurrent.futures import ProcessPoolExecutor
from multiprocessing import get_context

import numpy as np
import pytest

import graspforce as gf
from paper import EX1, EX2, NORMALS, POSITIONS, TANGENTS, solve_copy, solved, solver

WRENCHES = [np.array(EX1), np.array(EX2)]


def reference(wrench):
    s, report = solved(wrench)
    return report.force_norm, s.forces()


def test_two_threads_hammering_one_solver_stay_correct():
    shared = solver()
    expected = [reference(w) for w in WRENCHES]
    grasp = shared.grasp_matrix()
    failures = []

    def steps(k):
        for _ in range(300):
            with shared.locked():  # the sequence is one unit; each call also locks on its own
                shared.set_wrench(WRENCHES[k])
                report = shared.solve()
                forces = shared.forces()
            if report.status != gf.Status.OK or abs(report.force_norm - expected[k][0]) > 1e-9:
                failures.append((k, report))
            elif np.max(np.abs(forces - expected[k][1])) > 1e-9:
                failures.append((k, forces))
            # Single calls from both threads at once, unlocked by the caller.
            if not np.array_equal(shared.grasp_matrix(), grasp):
                failures.append((k, "grasp matrix"))
            shared.report()

    def work(k):
        try:
            steps(k)
        except Exception as error:  # an exception in a thread would not fail the test by itself
            failures.append((k, error))

    threads = [threading.Thread(target=work, args=(k,)) for k in (0, 1)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert failures == []


def configured():
    """Solvers with every kind of input set: contacts, a grasp matrix, options, limits, wrench."""
    a = solver(gf.options(method=gf.Method.DUAL_GRADIENT, step_size=0.7))
    a.set_normal_force_limits([0.1, 0.2, 0.1], [10.0, math.inf, 10.0])
    a.set_wrench(EX2)
    b = gf.Solver.from_grasp_matrix(solver().grasp_matrix(), [0.3, 0.4, 0.3], gf.options(pyramid_faces=6))
    b.set_wrench(EX1)
    c = solver()
    c.set_contacts(*(np.roll(x, 1, axis=0) for x in (POSITIONS, NORMALS, TANGENTS)), friction=[0.3, 0.5, 0.4])
    c.set_wrench(EX1)
    return [a, b, c]


def test_a_pickled_solver_solves_as_the_original():
    for original in configured():
        copy = pickle.loads(pickle.dumps(original))
        assert copy.num_contacts == original.num_contacts
        np.testing.assert_array_equal(copy.grasp_matrix(), original.grasp_matrix())
        a, b = original.solve(), copy.solve()
        assert a == b
        np.testing.assert_array_equal(copy.forces(), original.forces())


def test_a_solver_keeps_copies_of_its_inputs():
    positions, wrench = POSITIONS.copy(), np.array(EX2)
    s = gf.Solver.from_contacts(positions, NORMALS, TANGENTS, 0.3)
    s.set_wrench(wrench)
    expected = s.solve()
    positions[:] = 0.0
    wrench[:] = 0.0
    copy = pickle.loads(pickle.dumps(s))
    assert copy.solve() == expected


def test_pickled_solvers_solve_in_worker_processes():
    solvers = configured()
    here = [solve_copy(s) for s in solvers]
    with ProcessPoolExecutor(2, mp_context=get_context("spawn")) as pool:
        there = list(pool.map(solve_copy, [pickle.loads(pickle.dumps(s)) for s in solvers]))
    for (status, norm, forces), (status2, norm2, forces2) in zip(here, there):
        assert (status, norm) == (status2, norm2)
        np.testing.assert_array_equal(forces, forces2)


def test_a_closed_solver_does_not_pickle_a_handle():
    s = solver()
    s.set_wrench(EX1)
    copy = pickle.loads(pickle.dumps(s))
    s.close()
    assert copy.solve().status == gf.Status.OK
    with pytest.raises(gf.GraspforceError):
        s.solve()
