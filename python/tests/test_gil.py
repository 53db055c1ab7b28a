"""The long calls run without the GIL: while one thread is inside `gf_batch_solve_with_models`
(`Batch.solve`) or `gf_solver_solve_sequence` (`Solver.solve_sequence`), another Python thread
makes progress. A ticker thread records the time every few hundred iterations of a Python loop;
the C call is timed from just before to just after it, and ticks must fall well inside it (with
the GIL held through the call, none could: the ticker runs Python bytecode)."""

import math
import threading
import time

import numpy as np

import graspforce as gf
from graspforce import _capi
from paper import example, solver

MARGIN = 0.05  # seconds at each end of the call, more than the interpreter's switch interval


class Timed:
    """Stands in for the loaded library, timing the calls of one function."""

    def __init__(self, lib, name):
        self.lib, self.name, self.spans = lib, name, []

    def __getattr__(self, attr):
        function = getattr(self.lib, attr)
        if attr != self.name:
            return function

        def timed(*args):
            start = time.perf_counter()
            status = function(*args)
            self.spans.append((start, time.perf_counter()))
            return status

        return timed


def ticks_during(monkeypatch, name, call):
    """Runs `call` while a ticker thread ticks; returns the C call's span and the ticks inside it."""
    timed = Timed(_capi.lib, name)
    monkeypatch.setattr(_capi, "lib", timed)
    ticks, stop = [], threading.Event()

    def ticker():
        k = 0
        while not stop.is_set():
            k += 1
            if k % 200 == 0:
                ticks.append(time.perf_counter())

    thread = threading.Thread(target=ticker)
    thread.start()
    try:
        call()
    finally:
        stop.set()
        thread.join()
    [(start, end)] = timed.spans
    inside = [t for t in ticks if start + MARGIN < t < end - MARGIN]
    return end - start, len(inside)


def test_a_batch_solves_without_the_gil(monkeypatch):
    c = example("dask_candidates").candidates(40000, 11)
    with gf.Batch(1) as batch:
        span, inside = ticks_during(
            monkeypatch,
            "gf_batch_solve_with_models",
            lambda: batch.solve(c.offsets, c.wrenches, c.positions, c.normals, None, c.friction, c.models),
        )
    assert span > 4 * MARGIN, f"the batch took {span:.3f} s: too short to tell"
    assert inside >= 10, f"{inside} ticks in a {span:.3f} s batch"


def test_a_sequence_solves_without_the_gil(monkeypatch):
    angles = np.linspace(0, 4 * math.pi, 10_000)
    wrenches = np.zeros((len(angles), 6))
    wrenches[:, 0], wrenches[:, 1] = np.cos(angles), np.sin(angles)
    # The paper's gradient: some hundred steps a wrench, so the call is long and the conversion
    # of its reports to Python is short beside it.
    s = solver(gf.options(method=gf.Method.DUAL_GRADIENT, step_size=0.7, tolerance=1e-4))
    span, inside = ticks_during(monkeypatch, "gf_solver_solve_sequence", lambda: s.solve_sequence(wrenches))
    assert span > 4 * MARGIN, f"the sequence took {span:.3f} s: too short to tell"
    assert inside >= 10, f"{inside} ticks in a {span:.3f} s sequence"
