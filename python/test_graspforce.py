"""The C API through ctypes (python/graspforce.py): the report's examples, error statuses and struct
layouts (the shared test vectors are test_vectors.py). Standard library only:

    GRASPFORCE_LIB=build/lib/libgraspforce.so python3 -m unittest -v test_graspforce   (in python/)
"""

import ctypes
import math
import re
import unittest
from pathlib import Path

import graspforce as gf

ROOT = Path(__file__).resolve().parent.parent

S3 = math.sqrt(3.0)
EX1 = [0.0, 0.0, -1.0, 0.0, 0.0, 0.0]
EX2 = [1.0, -2.0, 5.0, -4.0, 1.0, 2.0]


def report_contacts():
    return [
        gf.contact((0.5, 1.5 * S3, 0.0), (-S3 / 2, -0.5, 0.0), (0.5, -S3 / 2, 0.0), 0.3),
        gf.contact((-1.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), 0.3),
        gf.contact((0.5, -1.5 * S3, 0.0), (-S3 / 2, 0.5, 0.0), (0.5, S3 / 2, 0.0), 0.3),
    ]


def solved(wrench, opts=None):
    solver = gf.Solver.from_contacts(report_contacts(), opts)
    solver.set_wrench(wrench)
    return solver, solver.solve()


class ReportExamples(unittest.TestCase):
    def test_exact_method_finds_the_pyramid_optima(self):
        for wrench, optimum in ((EX1, 2.4872326232), (EX2, 12.5732000947)):
            solver, report = solved(wrench)
            self.assertEqual(report.status, gf.GF_OK)
            self.assertAlmostEqual(report.force_norm, optimum, delta=1e-9)
            forces = solver.forces()
            self.assertAlmostEqual(math.sqrt(sum(x * x for x in forces)), report.force_norm, delta=1e-12)

    def test_dual_gradient_reproduces_the_printed_norms(self):
        opts = gf.options(method=gf.GF_METHOD_DUAL_GRADIENT, step_size=0.7, tolerance=1e-4)
        for wrench, printed in ((EX1, 2.4867), (EX2, 12.5725)):
            _, report = solved(wrench, opts)
            self.assertEqual(report.status, gf.GF_OK)
            self.assertAlmostEqual(report.force_norm, printed, delta=1.5e-3)


class Errors(unittest.TestCase):
    def test_invalid_geometry_and_options_raise_with_status_and_message(self):
        contacts = report_contacts()
        contacts[1].normal = gf._Vec3(0.0, 0.0, 0.0)
        with self.assertRaises(gf.GraspforceError) as caught:
            gf.Solver.from_contacts(contacts)
        self.assertEqual(caught.exception.status, gf.GF_INVALID_ARGUMENT)
        self.assertIn("contact 1", str(caught.exception))
        for field, value in (("friction_model", 7), ("method", 2), ("pyramid_faces", 2)):
            with self.assertRaises(gf.GraspforceError) as caught:
                gf.Solver.from_contacts(report_contacts(), gf.options(**{field: value}))
            self.assertEqual(caught.exception.status, gf.GF_INVALID_ARGUMENT, field)

    def test_raw_calls_return_the_documented_statuses(self):
        out = (ctypes.c_double * 9)()
        self.assertEqual(gf.lib.gf_solver_forces(None, out, 9), gf.GF_NULL_POINTER)
        self.assertEqual(gf.lib.gf_solver_set_wrench(None, None), gf.GF_NULL_POINTER)
        solver = gf.Solver.from_contacts(report_contacts())
        self.assertEqual(gf.lib.gf_solver_forces(solver._handle, out, 9), gf.GF_NOT_SOLVED)
        solver.set_wrench(EX1)
        solver.solve()
        self.assertEqual(gf.lib.gf_solver_forces(solver._handle, out, 8), gf.GF_BUFFER_TOO_SMALL)
        self.assertEqual(gf.lib.gf_solver_forces(solver._handle, out, 9), gf.GF_OK)
        solver.close()

    def test_infeasible_is_a_report_status_and_forces_raise_not_solved(self):
        solver, report = solved([0.0, 0.0, 100.0, 0.0, 0.0, 0.0], gf.options(max_normal_force=10.0))
        self.assertEqual(report.status, gf.GF_INFEASIBLE)
        with self.assertRaises(gf.GraspforceError) as caught:
            solver.forces()
        self.assertEqual(caught.exception.status, gf.GF_NOT_SOLVED)
        solver.set_wrench(EX1)
        self.assertEqual(solver.solve().status, gf.GF_OK, "the handle recovers")

    def test_status_strings_and_version(self):
        for unknown in (10, 1000, 2**32 - 1):
            self.assertEqual(gf.status_string(unknown), "unknown status")
        self.assertEqual(gf.status_string(gf.GF_OK), "ok")
        manifest = (ROOT / "Cargo.toml").read_text()
        package = manifest[manifest.index("[package]") :]
        version = re.search(r'^version = "(\d+)\.(\d+)\.(\d+)"', package, re.M)
        self.assertEqual(gf.version(), ".".join(version.groups()))
        major, minor, patch = (int(x) for x in version.groups())
        self.assertEqual(gf.version_number(), major * 10000 + minor * 100 + patch)

    def test_messages_name_their_kind_once(self):
        solver = gf.Solver.from_contacts(report_contacts())
        cases = (
            (lambda: solver.set_wrench([math.nan] * 6), "invalid argument"),
            (lambda: gf.Solver.from_contacts(report_contacts(), gf.options(method=9)), "invalid argument"),
            (solver.forces, "no solution available"),
        )
        for call, kind in cases:
            with self.assertRaises(gf.GraspforceError) as caught:
                call()
            text = str(caught.exception)
            self.assertTrue(text.startswith(kind + ": "), text)
            self.assertEqual(text.count(kind), 1, text)
        # The C message the binding shows is the library's own, unchanged.
        with self.assertRaises(gf.GraspforceError) as caught:
            solver.set_wrench([math.inf] * 6)
        self.assertEqual(str(caught.exception), gf.lib.gf_solver_last_error(solver._handle).decode())


class Lengths(unittest.TestCase):
    """Every array the binding hands to C has its length checked first (ValueError naming it):
    C never reads past a Python buffer. The handle is untouched and keeps solving."""

    def test_every_array_argument_has_its_length_checked(self):
        n = 3
        solver, _ = solved(EX1)
        g = solver.grasp_matrix()
        mu = [0.3] * n
        calls = (
            ("wrench", lambda: solver.set_wrench([0.0, 0.0, -1.0])),
            ("wrench", lambda: solver.set_wrench(EX1 + [0.0])),
            ("contacts", lambda: solver.set_contacts(report_contacts()[:2])),
            ("grasp_matrix", lambda: solver.set_grasp_matrix(g[:-1], mu)),
            ("friction", lambda: solver.set_grasp_matrix(g, mu[:2])),
            ("min", lambda: solver.set_normal_force_limits([0.0] * 2, [math.inf] * n)),
            ("max", lambda: solver.set_normal_force_limits([0.0] * n, [math.inf] * 4)),
            ("forces", lambda: solver.evaluate([0.0] * 8)),
            ("grasp_matrix", lambda: gf.Solver.from_grasp_matrix(g[:18], mu)),
            # from_grasp_matrix takes the contact count from `friction`.
            ("grasp_matrix", lambda: gf.Solver.from_grasp_matrix(g, mu + [0.3])),
            ("position", lambda: gf.contact((0.0, 1.0), (1.0, 0.0, 0.0))),
            ("normal", lambda: gf.contact((0.0, 0.0, 0.0), (1.0, 0.0, 0.0, 0.0))),
            ("tangent", lambda: gf.contact((0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0))),
        )
        before = solver.forces()
        for name, call in calls:
            with self.subTest(name):
                with self.assertRaises(ValueError) as caught:
                    call()
                text = str(caught.exception)
                self.assertTrue(text.startswith(name + ": ") and "expected" in text, text)
                self.assertEqual(solver.forces(), before, "nothing reached the handle")

    def test_right_lengths_are_accepted(self):
        solver, _ = solved(EX1)
        solver.set_contacts(report_contacts())
        solver.set_grasp_matrix(solver.grasp_matrix(), [0.3] * 3)
        solver.set_normal_force_limits([0.0] * 3, [math.inf] * 3)
        solver.set_wrench(EX1)
        self.assertEqual(solver.solve().status, gf.GF_OK)
        self.assertLessEqual(solver.evaluate(solver.forces()).equilibrium_residual, 1e-12)


class Layout(unittest.TestCase):
    """The Structures mirror the C structs; the same offsets are pinned by _Static_assert in
    cpp_tests/header/header_c.c (compiled as C11)."""

    def test_sizes_and_offsets(self):
        self.assertEqual(ctypes.sizeof(gf.GfContact), 80)
        self.assertEqual(ctypes.sizeof(gf.GfOptions), 56)
        self.assertEqual(gf.GfOptions.step_size.offset, 16)
        self.assertEqual(gf.GfOptions.max_iterations.offset, 32)
        self.assertEqual(gf.GfOptions.max_normal_force.offset, 48)
        self.assertEqual(ctypes.sizeof(gf.GfReport), 56)
        self.assertEqual(gf.GfReport.force_norm.offset, 8)
        self.assertEqual(gf.GfReport.active_constraints.offset, 48)

    def test_defaults_cross_by_value(self):
        o = gf.lib.gf_options_default()
        self.assertEqual((o.friction_model, o.pyramid_faces, o.method), (0, 12, 0))
        self.assertEqual((o.tolerance, o.max_iterations), (1e-4, 100000))
        self.assertTrue(math.isinf(o.max_normal_force))


if __name__ == "__main__":
    unittest.main()
