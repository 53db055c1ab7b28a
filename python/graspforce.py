"""ctypes binding of the graspforce C API (include/graspforce.h). Standard library only.

The library is loaded from $GRASPFORCE_LIB if set, else from this repository's CMake build
(build/lib/libgraspforce.so), else by its soname (an installed copy on the loader's path).

Two layers:
  * `lib`, the raw C functions with their argtypes/restypes, and the Structure classes
    GfContact, GfOptions, GfReport, GfEvaluation mirroring the C structs field for field;
  * `Solver`, a small Pythonic owner of one handle: usage errors raise GraspforceError, solve()
    returns the GfReport whatever its status (as the C++ wrapper does).

Every array a `Solver` method or `contact()` passes to C has its length checked first: a wrong
length raises ValueError naming the argument, and C never reads past a Python buffer. (The raw
`lib` functions check nothing: they are the C functions, with C's pointer contract.)
"""

import ctypes
import os
from pathlib import Path

GF_OK = 0
GF_INFEASIBLE = 1
GF_MAX_ITERATIONS = 2
GF_INVALID_ARGUMENT = 3
GF_NULL_POINTER = 4
GF_BUFFER_TOO_SMALL = 5
GF_NOT_SOLVED = 6
GF_INTERNAL_ERROR = 7
GF_DIVERGED = 8
GF_NUMERICAL_ERROR = 9

GF_FRICTION_MODEL_OUTER_PYRAMID = 0
GF_FRICTION_MODEL_INNER_PYRAMID = 1
GF_FRICTION_MODEL_EXACT_CONE = 2
GF_METHOD_EXACT = 0
GF_METHOD_DUAL_GRADIENT = 1

# Raised as GraspforceError by Solver.solve(); every other status is an outcome in the report.
_USAGE_ERRORS = (GF_INVALID_ARGUMENT, GF_NULL_POINTER, GF_BUFFER_TOO_SMALL, GF_INTERNAL_ERROR)

_Vec3 = ctypes.c_double * 3


class GfContact(ctypes.Structure):
    _fields_ = [
        ("position", _Vec3),
        ("normal", _Vec3),
        ("tangent", _Vec3),
        ("friction", ctypes.c_double),
    ]


class GfOptions(ctypes.Structure):
    _fields_ = [
        ("friction_model", ctypes.c_uint32),
        ("pyramid_faces", ctypes.c_uint32),
        ("method", ctypes.c_uint32),
        ("step_size", ctypes.c_double),
        ("tolerance", ctypes.c_double),
        ("max_iterations", ctypes.c_uint32),
        ("min_normal_force", ctypes.c_double),
        ("max_normal_force", ctypes.c_double),
    ]


class GfReport(ctypes.Structure):
    _fields_ = [
        ("status", ctypes.c_uint32),
        ("iterations", ctypes.c_uint32),
        ("force_norm", ctypes.c_double),
        ("equilibrium_residual", ctypes.c_double),
        ("model_violation", ctypes.c_double),
        ("cone_violation", ctypes.c_double),
        ("kkt_residual", ctypes.c_double),
        ("active_constraints", ctypes.c_uint32),
    ]


class GfEvaluation(ctypes.Structure):
    _fields_ = [
        ("force_norm", ctypes.c_double),
        ("equilibrium_residual", ctypes.c_double),
        ("model_violation", ctypes.c_double),
        ("cone_violation", ctypes.c_double),
    ]


def _library_path():
    explicit = os.environ.get("GRASPFORCE_LIB")
    if explicit:
        return explicit
    built = Path(__file__).resolve().parent.parent / "build" / "lib" / "libgraspforce.so"
    return str(built) if built.exists() else "libgraspforce.so.0"


lib = ctypes.CDLL(_library_path())

_Handle = ctypes.c_void_p  # GfSolver *, opaque
_Status = ctypes.c_uint32
_DoublePtr = ctypes.POINTER(ctypes.c_double)
_size_t = ctypes.c_size_t

_SIGNATURES = {
    "gf_options_default": (GfOptions, []),
    "gf_solver_create": (
        _Status,
        [ctypes.POINTER(GfContact), _size_t, ctypes.POINTER(GfOptions), ctypes.POINTER(_Handle)],
    ),
    "gf_solver_create_from_grasp_matrix": (
        _Status,
        [_DoublePtr, _size_t, _DoublePtr, ctypes.POINTER(GfOptions), ctypes.POINTER(_Handle)],
    ),
    "gf_solver_set_contacts": (_Status, [_Handle, ctypes.POINTER(GfContact), _size_t]),
    "gf_solver_set_grasp_matrix": (_Status, [_Handle, _DoublePtr, _size_t, _DoublePtr]),
    "gf_solver_set_normal_force_limits": (_Status, [_Handle, _DoublePtr, _DoublePtr, _size_t]),
    "gf_solver_set_wrench": (_Status, [_Handle, _DoublePtr]),
    "gf_solver_solve": (_Status, [_Handle, ctypes.POINTER(GfReport)]),
    "gf_solver_report": (_Status, [_Handle, ctypes.POINTER(GfReport)]),
    "gf_solver_reset_warm_start": (_Status, [_Handle]),
    "gf_solver_forces": (_Status, [_Handle, _DoublePtr, _size_t]),
    "gf_solver_object_forces": (_Status, [_Handle, _DoublePtr, _size_t]),
    "gf_solver_grasp_matrix": (_Status, [_Handle, _DoublePtr, _size_t]),
    "gf_solver_evaluate": (_Status, [_Handle, _DoublePtr, _size_t, ctypes.POINTER(GfEvaluation)]),
    "gf_solver_num_contacts": (_Status, [_Handle, ctypes.POINTER(_size_t)]),
    "gf_solver_last_error": (ctypes.c_char_p, [_Handle]),
    "gf_status_string": (ctypes.c_char_p, [ctypes.c_uint32]),
    "gf_version": (ctypes.c_char_p, []),
    "gf_version_number": (ctypes.c_uint32, []),
    "gf_solver_destroy": (None, [_Handle]),
}

for _name, (_restype, _argtypes) in _SIGNATURES.items():
    _function = getattr(lib, _name)
    _function.restype = _restype
    _function.argtypes = _argtypes


def status_string(status):
    return lib.gf_status_string(status).decode()


def version():
    return lib.gf_version().decode()


def version_number():
    """major * 10000 + minor * 100 + patch of the loaded library (0.2.0 is 200)."""
    return lib.gf_version_number()


def options(**fields):
    """gf_options_default() with the given fields changed."""
    o = lib.gf_options_default()
    for name, value in fields.items():
        if not hasattr(o, name):
            raise AttributeError(f"GfOptions has no field {name!r}")
        setattr(o, name, value)
    return o


def contact(position, normal, tangent=(0.0, 0.0, 0.0), friction=0.5):
    return GfContact(
        _doubles(position, 3, "position"), _doubles(normal, 3, "normal"), _doubles(tangent, 3, "tangent"), friction
    )


class GraspforceError(Exception):
    """A failed call: `status` (a GF_* value) and the library's message, which names its kind
    ("invalid argument: ..."); the status name stands in only when the message is empty."""

    def __init__(self, status, message):
        super().__init__(message or status_string(status))
        self.status = status


def _doubles(values, count, what):
    """A C array of exactly `count` doubles, or ValueError naming `what`."""
    values = list(values)
    if len(values) != count:
        raise ValueError(f"{what}: {count} values expected, {len(values)} given")
    return (ctypes.c_double * count)(*values)


def _contacts(contacts, count):
    contacts = list(contacts)
    if len(contacts) != count:
        raise ValueError(f"contacts: {count} expected, {len(contacts)} given")
    return (GfContact * count)(*contacts)


class Solver:
    """Owns one GfSolver handle. Use as a context manager, or call close()."""

    def __init__(self, handle, num_contacts):
        self._handle = handle
        self.num_contacts = num_contacts

    @classmethod
    def from_contacts(cls, contacts, opts=None):
        n = len(contacts)
        array = _contacts(contacts, n)
        return cls._create(lambda out: lib.gf_solver_create(array, n, _opt_ref(opts), out), n)

    @classmethod
    def from_grasp_matrix(cls, grasp_matrix, friction, opts=None):
        """grasp_matrix: 6 x 3n values, column-major; friction: n coefficients."""
        n = len(friction)
        g, mu = _doubles(grasp_matrix, 18 * n, "grasp_matrix"), _doubles(friction, n, "friction")
        return cls._create(lambda out: lib.gf_solver_create_from_grasp_matrix(g, n, mu, _opt_ref(opts), out), n)

    @classmethod
    def _create(cls, create, num_contacts):
        handle = _Handle()
        status = create(ctypes.byref(handle))
        if status != GF_OK:
            raise GraspforceError(status, lib.gf_solver_last_error(None).decode())
        return cls(handle, num_contacts)

    def close(self):
        lib.gf_solver_destroy(self._handle)
        self._handle = _Handle()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __del__(self):
        if getattr(self, "_handle", None):
            self.close()

    def _check(self, status):
        if status != GF_OK:
            raise GraspforceError(status, lib.gf_solver_last_error(self._handle).decode())

    def set_wrench(self, wrench):
        """wrench: [fx, fy, fz, tx, ty, tz]."""
        self._check(lib.gf_solver_set_wrench(self._handle, _doubles(wrench, 6, "wrench")))

    def set_contacts(self, contacts):
        """New geometry for the same number of contacts."""
        array = _contacts(contacts, self.num_contacts)
        self._check(lib.gf_solver_set_contacts(self._handle, array, self.num_contacts))

    def set_grasp_matrix(self, grasp_matrix, friction):
        """grasp_matrix: 6 x 3n values, column-major; friction: n coefficients."""
        n = self.num_contacts
        g, mu = _doubles(grasp_matrix, 18 * n, "grasp_matrix"), _doubles(friction, n, "friction")
        self._check(lib.gf_solver_set_grasp_matrix(self._handle, g, n, mu))

    def set_normal_force_limits(self, min_forces, max_forces):
        """Per-contact limits min_forces[i] <= fn_i <= max_forces[i] (max may be math.inf)."""
        n = self.num_contacts
        lo, hi = _doubles(min_forces, n, "min"), _doubles(max_forces, n, "max")
        self._check(lib.gf_solver_set_normal_force_limits(self._handle, lo, hi, n))

    def solve(self):
        """The GfReport of the solve, whatever its status (see report.status)."""
        report = GfReport()
        status = lib.gf_solver_solve(self._handle, ctypes.byref(report))
        if status in _USAGE_ERRORS:
            self._check(status)
        return report

    def forces(self):
        """The optimal local forces [fn, ft1, ft2] per contact; raises unless the solve succeeded."""
        out = (ctypes.c_double * (3 * self.num_contacts))()
        self._check(lib.gf_solver_forces(self._handle, out, len(out)))
        return list(out)

    def grasp_matrix(self):
        out = (ctypes.c_double * (18 * self.num_contacts))()
        self._check(lib.gf_solver_grasp_matrix(self._handle, out, len(out)))
        return list(out)

    def evaluate(self, forces):
        """Figures (GfEvaluation) of forces computed elsewhere against this grasp and wrench."""
        out = GfEvaluation()
        f = _doubles(forces, 3 * self.num_contacts, "forces")
        self._check(lib.gf_solver_evaluate(self._handle, f, len(f), ctypes.byref(out)))
        return out


def _opt_ref(opts):
    return None if opts is None else ctypes.byref(opts)
