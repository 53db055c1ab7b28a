"""The package against the report's examples, the error statuses and the version (ported from the
former python/test_graspforce.py; the shared vectors are test_vectors.py)."""

import ctypes
import math
import re
import subprocess
import sys

import numpy as np
import pytest

import graspforce as gf
from graspforce import _capi
from paper import EX1, EX2, NORMALS, POSITIONS, ROOT, TANGENTS, solved, solver


@pytest.mark.parametrize("wrench, optimum", [(EX1, 2.4872326232), (EX2, 12.5732000947)])
def test_exact_method_finds_the_pyramid_optima(wrench, optimum):
    s, report = solved(wrench)
    assert report.status == gf.Status.OK
    assert report.force_norm == pytest.approx(optimum, abs=1e-9)
    forces = s.forces()
    assert forces.shape == (9,) and forces.dtype == np.float64
    assert np.linalg.norm(forces) == pytest.approx(report.force_norm, abs=1e-12)
    assert list(s.offsets) == [0, 3, 6, 9]


@pytest.mark.parametrize("wrench, printed", [(EX1, 2.4867), (EX2, 12.5725)])
def test_dual_gradient_reproduces_the_printed_norms(wrench, printed):
    opts = gf.options(method=gf.Method.DUAL_GRADIENT, step_size=0.7, tolerance=1e-4)
    _, report = solved(wrench, opts)
    assert report.status == gf.Status.OK
    assert report.force_norm == pytest.approx(printed, abs=1.5e-3)


def test_object_forces_balance_the_wrench():
    s, _ = solved(EX2)
    f = s.object_forces()
    assert f.shape == (3, 3)
    np.testing.assert_allclose(f.sum(axis=0), -np.array(EX2[:3]), atol=1e-9)
    torque = np.cross(POSITIONS, f).sum(axis=0)
    np.testing.assert_allclose(torque, -np.array(EX2[3:]), atol=1e-9)


def test_grasp_matrix_round_trips_through_a_second_solver():
    s, report = solved(EX2)
    g = s.grasp_matrix()
    assert g.shape == (6, 9)
    # Column 3i is contact i's normal in the force rows.
    np.testing.assert_allclose(g[:3, 0::3].T, NORMALS, atol=1e-15)
    with gf.Solver.from_grasp_matrix(g, [0.3] * 3) as other:
        other.set_wrench(EX2)
        assert other.solve().force_norm == pytest.approx(report.force_norm, abs=1e-12)


def test_invalid_geometry_and_options_raise_with_status_and_message():
    normals = NORMALS.copy()
    normals[1] = 0.0
    with pytest.raises(gf.GraspforceError) as caught:
        gf.Solver.from_contacts(POSITIONS, normals, TANGENTS, 0.3)
    assert caught.value.status == gf.Status.INVALID_ARGUMENT
    assert "contact 1" in str(caught.value)
    for field, value in (("friction_model", 7), ("method", 4), ("pyramid_faces", 2)):
        with pytest.raises(gf.GraspforceError) as caught:
            solver(gf.options(**{field: value}))
        assert caught.value.status == gf.Status.INVALID_ARGUMENT, field


def test_raw_calls_return_the_documented_statuses():
    out = (ctypes.c_double * 9)()
    assert _capi.lib.gf_solver_forces(None, out, 9) == gf.Status.NULL_POINTER
    assert _capi.lib.gf_solver_set_wrench(None, None) == gf.Status.NULL_POINTER
    s = solver()
    assert _capi.lib.gf_solver_forces(s._handle, out, 9) == gf.Status.NOT_SOLVED
    s.set_wrench(EX1)
    s.solve()
    assert _capi.lib.gf_solver_forces(s._handle, out, 8) == gf.Status.BUFFER_TOO_SMALL
    assert _capi.lib.gf_solver_forces(s._handle, out, 9) == gf.Status.OK
    s.close()
    with pytest.raises(gf.GraspforceError) as caught:
        s.solve()
    assert caught.value.status == gf.Status.NULL_POINTER


def test_infeasible_is_a_report_status_and_forces_raise_not_solved():
    s, report = solved([0.0, 0.0, 100.0, 0.0, 0.0, 0.0], gf.options(max_normal_force=10.0))
    assert report.status == gf.Status.INFEASIBLE
    assert s.report() == report
    with pytest.raises(gf.GraspforceError) as caught:
        s.forces()
    assert caught.value.status == gf.Status.NOT_SOLVED
    s.set_wrench(EX1)
    assert s.solve().status == gf.Status.OK, "the handle recovers"


def test_max_iterations_is_a_report_status():
    s, report = solved(EX2, gf.options(method=gf.Method.DUAL_GRADIENT, step_size=0.7, max_iterations=3))
    assert report.status == gf.Status.MAX_ITERATIONS
    assert report.iterations == 3
    with pytest.raises(gf.GraspforceError) as caught:
        s.forces()
    assert caught.value.status == gf.Status.MAX_ITERATIONS
    iterate = s.forces(last_iterate=True)
    assert np.linalg.norm(iterate) == pytest.approx(report.force_norm, abs=1e-12)
    assert s.evaluate(iterate).equilibrium_residual == pytest.approx(report.equilibrium_residual, abs=1e-12)
    s.set_wrench(EX1)
    with pytest.raises(gf.GraspforceError) as caught:
        s.forces(last_iterate=True)
    assert caught.value.status == gf.Status.NOT_SOLVED


def test_status_strings_and_version():
    for unknown in (10, 1000, 2**32 - 1):
        assert gf.status_string(unknown) == "unknown status"
    assert gf.status_string(gf.Status.OK) == "ok"
    manifest = (ROOT / "Cargo.toml").read_text()
    package = manifest[manifest.index("[package]") :]
    version = re.search(r'^version = "(\d+)\.(\d+)\.(\d+)"', package, re.M)
    assert gf.__version__ == ".".join(version.groups())
    assert gf.__version__ == _capi.lib.gf_version().decode()
    major, minor, patch = (int(x) for x in version.groups())
    assert gf.version_number() == major * 10000 + minor * 100 + patch


def test_the_distribution_carries_the_library_version():
    from importlib.metadata import version

    assert version("graspforce") == gf.__version__


def test_messages_name_their_kind_once():
    s = solver()
    cases = (
        (lambda: s.set_wrench([2e100] * 6), "invalid argument"),
        (lambda: solver(gf.options(method=9)), "invalid argument"),
        (s.forces, "no solution available"),
    )
    for call, kind in cases:
        with pytest.raises(gf.GraspforceError) as caught:
            call()
        text = str(caught.value)
        assert text.startswith(kind + ": "), text
        assert text.count(kind) == 1, text
    # The C message the package shows is the library's own, unchanged.
    with pytest.raises(gf.GraspforceError) as caught:
        s.set_wrench([-2e100] * 6)
    assert str(caught.value) == _capi.lib.gf_solver_last_error(s._handle).decode()


def test_defaults_cross_by_value():
    o = gf.options()
    assert (o.friction_model, o.pyramid_faces, o.method) == (0, 12, 0)
    assert (o.tolerance, o.max_iterations, o.step_size, o.min_normal_force) == (1e-4, 100000, 0.0, 0.0)
    assert math.isinf(o.max_normal_force)


def test_layout_sizes_and_offsets():
    """The sizes the C side pins with _Static_assert in cpp_tests/header/header_c.c."""
    assert ctypes.sizeof(_capi.GfContact) == 80
    assert ctypes.sizeof(_capi.GfOptions) == 56
    assert _capi.GfOptions.step_size.offset == 16
    assert _capi.GfOptions.max_iterations.offset == 32
    assert _capi.GfOptions.max_normal_force.offset == 48
    assert ctypes.sizeof(_capi.GfReport) == 56
    assert _capi.GfReport.force_norm.offset == 8
    assert _capi.GfReport.active_constraints.offset == 48


def test_paper_examples_script_agrees_with_the_report():
    run = subprocess.run([sys.executable, str(ROOT / "examples" / "paper_examples.py")], capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "all numbers agree" in run.stdout


def test_grasp_file_example_solves_the_shared_vectors_as_expected():
    run = subprocess.run([sys.executable, str(ROOT / "examples" / "grasp_file.py")], capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "66 grasps, 92 cases: all as expected" in run.stdout
