"""The C ABI of include/graspforce.h through ctypes, over the library bundled in this package.

Everything here mirrors the header: the struct layouts, the enumeration values and the function
signatures. tests/test_header.py parses the header and fails when any of them differs, so a
change of the C ABI cannot leave this file behind silently. The raw functions check nothing:
they are the C functions, with C's pointer contract; the checked layer is graspforce.Solver.
"""

import ctypes
import enum
from pathlib import Path

LIBRARY = Path(__file__).resolve().parent / "libgraspforce.so"


class Status(enum.IntEnum):
    """`GfStatus`: the status of every fallible call (stable numbers of the ABI)."""

    OK = 0
    INFEASIBLE = 1
    MAX_ITERATIONS = 2
    INVALID_ARGUMENT = 3
    NULL_POINTER = 4
    BUFFER_TOO_SMALL = 5
    NOT_SOLVED = 6
    INTERNAL_ERROR = 7
    DIVERGED = 8
    NUMERICAL_ERROR = 9


class FrictionModel(enum.IntEnum):
    """`GfFrictionModel`: the friction model of `Options.friction_model`."""

    OUTER_PYRAMID = 0
    INNER_PYRAMID = 1
    EXACT_CONE = 2


class Method(enum.IntEnum):
    """`GfMethod`: the method of `Options.method`."""

    EXACT = 0
    DUAL_GRADIENT = 1
    ADAPTIVE_GRADIENT = 2
    ACTIVE_SET = 3


class Quality(enum.IntEnum):
    """`GfQuality`: the norm of `gf_solver_epsilon_quality`."""

    L1 = 0
    LINF = 1


# The header's prefix of each enumeration's constants (GF_OK, GF_FRICTION_MODEL_EXACT_CONE, ...).
ENUM_PREFIXES = {
    "GfStatus": (Status, "GF_"),
    "GfFrictionModel": (FrictionModel, "GF_FRICTION_MODEL_"),
    "GfMethod": (Method, "GF_METHOD_"),
    "GfQuality": (Quality, "GF_QUALITY_"),
}

MAX_CONTACTS = 256
MAX_PYRAMID_FACES = 4096
MAX_MAGNITUDE = 1e100

_Vec3 = ctypes.c_double * 3


class GfContact(ctypes.Structure):
    """`struct GfContact`."""

    _fields_ = [("position", _Vec3), ("normal", _Vec3), ("tangent", _Vec3), ("friction", ctypes.c_double)]


class GfOptions(ctypes.Structure):
    """`struct GfOptions`."""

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
    """`struct GfReport`."""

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
    """`struct GfEvaluation`."""

    _fields_ = [
        ("force_norm", ctypes.c_double),
        ("equilibrium_residual", ctypes.c_double),
        ("model_violation", ctypes.c_double),
        ("cone_violation", ctypes.c_double),
    ]


STRUCTS = {"GfContact": GfContact, "GfOptions": GfOptions, "GfReport": GfReport, "GfEvaluation": GfEvaluation}

Handle = ctypes.c_void_p  # GfSolver *, opaque
_Status = ctypes.c_uint32
_Doubles = ctypes.POINTER(ctypes.c_double)
_Size = ctypes.c_size_t

SIGNATURES = {
    "gf_options_default": (GfOptions, []),
    "gf_solver_create": (
        _Status,
        [ctypes.POINTER(GfContact), _Size, ctypes.POINTER(GfOptions), ctypes.POINTER(Handle)],
    ),
    "gf_solver_create_from_grasp_matrix": (
        _Status,
        [_Doubles, _Size, _Doubles, ctypes.POINTER(GfOptions), ctypes.POINTER(Handle)],
    ),
    "gf_solver_set_contacts": (_Status, [Handle, ctypes.POINTER(GfContact), _Size]),
    "gf_solver_set_grasp_matrix": (_Status, [Handle, _Doubles, _Size, _Doubles]),
    "gf_solver_set_normal_force_limits": (_Status, [Handle, _Doubles, _Doubles, _Size]),
    "gf_solver_set_wrench": (_Status, [Handle, _Doubles]),
    "gf_solver_solve": (_Status, [Handle, ctypes.POINTER(GfReport)]),
    "gf_solver_report": (_Status, [Handle, ctypes.POINTER(GfReport)]),
    "gf_solver_reset_warm_start": (_Status, [Handle]),
    "gf_solver_forces": (_Status, [Handle, _Doubles, _Size]),
    "gf_solver_object_forces": (_Status, [Handle, _Doubles, _Size]),
    "gf_solver_grasp_matrix": (_Status, [Handle, _Doubles, _Size]),
    "gf_solver_evaluate": (_Status, [Handle, _Doubles, _Size, ctypes.POINTER(GfEvaluation)]),
    "gf_solver_num_contacts": (_Status, [Handle, ctypes.POINTER(_Size)]),
    "gf_solver_last_error": (ctypes.c_char_p, [Handle]),
    "gf_status_string": (ctypes.c_char_p, [ctypes.c_uint32]),
    "gf_version": (ctypes.c_char_p, []),
    "gf_version_number": (ctypes.c_uint32, []),
    "gf_solver_destroy": (None, [Handle]),
}

# Batch solving: one grasp through many wrenches, and many grasps in parallel (a GfBatch handle).
MAX_THREADS = 256
MAX_BATCH_SIZE = 4294967295
BatchHandle = ctypes.c_void_p  # GfBatch *, opaque
_Uint32s = ctypes.POINTER(ctypes.c_uint32)

SIGNATURES.update(
    {
        "gf_solver_solve_sequence": (
            _Status,
            [Handle, _Doubles, _Size, _Doubles, _Size, ctypes.POINTER(GfReport), _Size],
        ),
        "gf_batch_create": (_Status, [_Size, ctypes.POINTER(GfOptions), ctypes.POINTER(BatchHandle)]),
        "gf_batch_num_threads": (_Status, [BatchHandle, ctypes.POINTER(_Size)]),
        "gf_batch_solve": (
            _Status,
            [
                BatchHandle,
                ctypes.POINTER(GfContact),
                _Size,
                ctypes.POINTER(_Size),
                _Size,
                _Doubles,
                _Doubles,
                _Size,
                ctypes.POINTER(GfReport),
                _Size,
                _Uint32s,
                _Size,
            ],
        ),
        "gf_batch_last_error": (ctypes.c_char_p, [BatchHandle]),
        "gf_batch_destroy": (None, [BatchHandle]),
    }
)

# Grasp analysis (docs/design.md §7).
SIGNATURES.update(
    {
        "gf_solver_force_closure": (_Status, [Handle, ctypes.POINTER(ctypes.c_uint32), _Doubles, _Size]),
        "gf_solver_max_wrench": (_Status, [Handle, _Doubles, _Doubles]),
        "gf_solver_min_friction": (_Status, [Handle, _Doubles]),
        "gf_solver_epsilon_quality": (_Status, [Handle, ctypes.c_uint32, ctypes.c_double, _Doubles, _Doubles]),
    }
)

# Contact models (soft fingers, frictionless contacts), the solvers that take them and the batch
# of mixed grasps.
class ContactKind(enum.IntEnum):
    """`GfContactKind`: the kind of `GfContactModel.kind`."""

    HARD = 0
    SOFT = 1
    FRICTIONLESS = 2


ENUM_PREFIXES["GfContactKind"] = (ContactKind, "GF_CONTACT_")


class GfContactModel(ctypes.Structure):
    """`struct GfContactModel`."""

    _fields_ = [("kind", ctypes.c_uint32), ("torsion", ctypes.c_double)]


STRUCTS["GfContactModel"] = GfContactModel
_Models = ctypes.POINTER(GfContactModel)

SIGNATURES.update(
    {
        "gf_solver_create_with_models": (
            _Status,
            [ctypes.POINTER(GfContact), _Models, _Size, ctypes.POINTER(GfOptions), ctypes.POINTER(Handle)],
        ),
        "gf_solver_create_from_grasp_matrix_with_models": (
            _Status,
            [_Doubles, _Doubles, _Models, _Size, ctypes.POINTER(GfOptions), ctypes.POINTER(Handle)],
        ),
        "gf_solver_num_forces": (_Status, [Handle, ctypes.POINTER(_Size)]),
        # gf_batch_solve's parameters with the models after the contacts.
        "gf_batch_solve_with_models": (
            _Status,
            SIGNATURES["gf_batch_solve"][1][:2] + [_Models] + SIGNATURES["gf_batch_solve"][1][2:],
        ),
        "gf_batch_force_offsets": (_Status, [_Models, _Size, ctypes.POINTER(_Size), _Size, ctypes.POINTER(_Size), _Size]),
    }
)


def _load() -> ctypes.CDLL:
    if not LIBRARY.exists():
        raise ImportError(
            f"graspforce: {LIBRARY} is missing; this is the source tree, not a built package "
            "(install it with `pip install ./python` from the repository root)"
        )
    library = ctypes.CDLL(str(LIBRARY))
    for name, (restype, argtypes) in SIGNATURES.items():
        function = getattr(library, name)
        function.restype = restype
        function.argtypes = argtypes
    return library


lib = _load()
