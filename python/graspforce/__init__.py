"""graspforce: minimum-norm grasp forces inside friction cones, through the library's C ABI.

The package bundles `libgraspforce.so` (built from the repository's Rust sources by
`pip install ./python`) and binds it with ctypes (`graspforce._capi`, checked against
include/graspforce.h by the tests). Arrays are numpy arrays of float64.

Errors follow the C++ wrapper (include/graspforce.hpp): usage errors raise; solve outcomes are
returned. A malformed array (wrong shape or length, a dtype that is not real numbers, NaN or an
infinity where the C API needs a finite value) raises `TypeError` or `ValueError` naming the
argument before any C call, so C never reads or writes past a buffer. A call the library refuses
raises `GraspforceError` carrying the status and the library's message (GF_INVALID_ARGUMENT,
GF_NULL_POINTER, GF_BUFFER_TOO_SMALL, GF_INTERNAL_ERROR, and GF_NOT_SOLVED when forces are read
without a solution). `Solver.solve()` returns a `Report` whatever the outcome: GF_INFEASIBLE,
GF_MAX_ITERATIONS, GF_DIVERGED and GF_NUMERICAL_ERROR are its `status`, not exceptions.

Contacts have a force model each (`Model`: hard, soft finger with a torsion, frictionless; the
`models=` argument of `Solver.from_contacts`, `Solver.from_grasp_matrix` and `Batch.solve`), so
forces are one flat array with per-contact offsets (`Solver.offsets`).

The long calls (`Batch.solve`, `Solver.solve_sequence`) run without the GIL: ctypes releases it
around every call into a `ctypes.CDLL` library, which is how `graspforce._capi` loads it, so other
Python threads run while the library works.
"""

from __future__ import annotations

import contextlib
import ctypes
import dataclasses
import math
import threading
from typing import Any, Iterator, Optional, Sequence, Tuple

import numpy as np
import numpy.typing as npt

from . import _capi
from ._capi import ContactKind, FrictionModel, Method, Status
from ._capi import Quality  # grasp analysis: the epsilon quality's norm

__all__ = [
    "Batch",
    "BatchResult",
    "ContactKind",
    "Evaluation",
    "FrictionModel",
    "GraspforceError",
    "Method",
    "Options",
    "Quality",
    "Report",
    "Solver",
    "Status",
    "options",
    "force_offsets",
    "status_string",
    "version_number",
]

ArrayLike = npt.ArrayLike

# Raised by Solver.solve(); every other status is an outcome carried by the report.
_USAGE_ERRORS = frozenset(
    {Status.INVALID_ARGUMENT, Status.NULL_POINTER, Status.BUFFER_TOO_SMALL, Status.INTERNAL_ERROR}
)
# The statuses after which gf_solver_forces writes the last iterate.
_ITERATE_STATUSES = frozenset({Status.OK, Status.MAX_ITERATIONS, Status.DIVERGED})


def status_string(status: int) -> str:
    """The library's name of any status integer ("unknown status" for values it does not know)."""
    return _capi.lib.gf_status_string(_uint32(status, "status")).decode()


def version_number() -> int:
    """major * 10000 + minor * 100 + patch of the bundled library (0.2.0 is 200)."""
    return int(_capi.lib.gf_version_number())


__version__: str = _capi.lib.gf_version().decode()


class GraspforceError(Exception):
    """A call the library refused: `status` (a `Status`) and the library's message, which names
    its kind once ("invalid argument: ..."); the status name stands in when the message is empty."""

    def __init__(self, status: int, message: str) -> None:
        super().__init__(message or status_string(status))
        self.status = _status(status)


@dataclasses.dataclass(frozen=True)
class Options:
    """`GfOptions` (see include/graspforce.h for each field); build one with `options(...)`."""

    friction_model: int
    pyramid_faces: int
    method: int
    step_size: float
    tolerance: float
    max_iterations: int
    min_normal_force: float
    max_normal_force: float

    def _to_c(self) -> _capi.GfOptions:
        c = _capi.GfOptions()
        for name, ctype in _capi.GfOptions._fields_:
            value = getattr(self, name)
            setattr(c, name, _uint32(value, name) if ctype is ctypes.c_uint32 else _float(value, name))
        return c


def _from_c(cls: Any, struct: ctypes.Structure) -> Any:
    return cls(**{name: getattr(struct, name) for name, _ in struct._fields_})


_DEFAULT_OPTIONS: Options = _from_c(Options, _capi.lib.gf_options_default())


def options(**changes: Any) -> Options:
    """The library's default options (`gf_options_default()`) with the given fields changed."""
    unknown = set(changes) - {f.name for f in dataclasses.fields(Options)}
    if unknown:
        raise TypeError(f"options: no field {sorted(unknown)[0]!r} in GfOptions")
    return dataclasses.replace(_DEFAULT_OPTIONS, **changes)


@dataclasses.dataclass(frozen=True)
class Report:
    """`GfReport`, the figures of one solve; `status` is a `Status` (an int if the library is newer)."""

    status: int
    iterations: int
    force_norm: float
    equilibrium_residual: float
    model_violation: float
    cone_violation: float
    kkt_residual: float
    active_constraints: int


@dataclasses.dataclass(frozen=True)
class Evaluation:
    """`GfEvaluation`, the figures of forces checked with `Solver.evaluate`."""

    force_norm: float
    equilibrium_residual: float
    model_violation: float
    cone_violation: float


def _status(value: int) -> int:
    try:
        return Status(value)
    except ValueError:
        return value


def _uint32(value: Any, name: str) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"{name}: expected an integer, got {type(value).__name__}")
    if not 0 <= value < 2**32:
        raise ValueError(f"{name}: {value} is outside the 32-bit unsigned range")
    return int(value)


def _float(value: Any, name: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise TypeError(f"{name}: expected a real number, got {type(value).__name__}")
    return float(value)


def _array(value: ArrayLike, shape: Tuple[int, ...], name: str, finite: bool = True, order: str = "C") -> np.ndarray:
    """`value` as a contiguous float64 array of exactly `shape` (in `order`), or TypeError /
    ValueError naming `name`. With `finite`, NaN and infinities are refused; otherwise NaN is."""
    raw = _asarray(value, name)
    if raw.dtype.kind not in "iuf":
        raise TypeError(f"{name}: expected real numbers (float64 or integers), got dtype {raw.dtype}")
    if raw.shape != shape:
        raise ValueError(f"{name}: expected shape {shape}, got {raw.shape}")
    # Always a copy: the solver keeps it for pickling, and the caller may change their array later.
    array = np.array(raw, dtype=np.float64, order=order)
    if finite:
        if not _all_finite(array):
            raise ValueError(f"{name}: expected finite values, got {array[~np.isfinite(array)][0]}")
    elif np.isnan(array).any():
        raise ValueError(f"{name}: NaN is not a value")
    return array


# Up to this many values, a Python loop over the values tests finiteness faster than numpy's
# ufunc and reduction, whose fixed call cost dominates a wrench's six values.
_SMALL = 64


def _all_finite(array: np.ndarray) -> bool:
    if array.size <= _SMALL:
        return all(map(math.isfinite, array.ravel(order="K").tolist()))
    return bool(np.isfinite(array).all())


def _asarray(value: ArrayLike, name: str) -> np.ndarray:
    try:
        return np.asarray(value)
    except (ValueError, TypeError) as error:  # ragged nested sequences
        raise ValueError(f"{name}: not an array of numbers ({error})") from None


def _per_contact(value: ArrayLike, n: int, name: str, finite: bool = True) -> np.ndarray:
    """One value for every contact (a scalar is repeated), as `_array` checks it."""
    raw = _asarray(value, name)
    if raw.ndim == 0 and raw.dtype.kind in "iuf":
        raw = np.full(n, raw)
    return _array(raw, (n,), name, finite)


def _doubles(array: np.ndarray) -> Any:
    """A `double *` to the data of `array` (float64, C or Fortran contiguous), no copy. A ctypes
    array over the same buffer passes for the pointer at a third of the cost of
    `array.ctypes.data_as`, and holds the buffer for the call; read-only arrays, which it cannot
    take, go through `data_as`."""
    if not array.flags.writeable:
        return array.ctypes.data_as(ctypes.POINTER(ctypes.c_double))
    flat = array.reshape(-1, order="A")
    return (ctypes.c_double * flat.size).from_buffer(flat)


def _contacts(
    positions: ArrayLike,
    normals: ArrayLike,
    tangents: Optional[ArrayLike],
    friction: ArrayLike,
    n: Optional[int] = None,
) -> Tuple[Any, Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]]:
    """The C array of contacts and the checked inputs it was built from (kept for pickling)."""
    if n is None:
        shape = _asarray(positions, "positions").shape
        if len(shape) != 2 or not 1 <= shape[0] <= _capi.MAX_CONTACTS:
            raise ValueError(f"positions: expected shape (n, 3) with 1 <= n <= {_capi.MAX_CONTACTS}, got {shape}")
        n = shape[0]
    p = _array(positions, (n, 3), "positions")
    nrm = _array(normals, (n, 3), "normals")
    t = np.zeros((n, 3)) if tangents is None else _array(tangents, (n, 3), "tangents")
    mu = _per_contact(friction, n, "friction")
    array = (_capi.GfContact * n)()
    for i in range(n):
        array[i] = _capi.GfContact(_capi._Vec3(*p[i]), _capi._Vec3(*nrm[i]), _capi._Vec3(*t[i]), mu[i])
    return array, (p, nrm, t, mu)


def _count(value: ArrayLike, name: str, ndim: int) -> int:
    """n, the leading dimension of an argument of `ndim` dimensions (1 <= n <= 256)."""
    shape = _asarray(value, name).shape
    if len(shape) != ndim or not 1 <= shape[0] <= _capi.MAX_CONTACTS:
        expected = "(n, 3)" if ndim == 2 else "(n,)"
        raise ValueError(f"{name}: expected shape {expected} with 1 <= n <= {_capi.MAX_CONTACTS}, got {shape}")
    return shape[0]


def _grasp_matrix(grasp_matrix: ArrayLike, friction: ArrayLike, n: int, columns: int) -> Tuple[np.ndarray, np.ndarray]:
    """The `6 x columns` grasp matrix column-major (as C reads it) and the n friction coefficients."""
    return _array(grasp_matrix, (6, columns), "grasp_matrix", order="F"), _per_contact(friction, n, "friction")


def _models(models: Optional[Sequence["Model"]], n: int) -> Tuple[Any, Tuple["Model", ...]]:
    """The C array of n contact models (None when `models` is None: every contact hard, for the
    functions without models) and the checked models: a sequence of n `Model` values whose kind
    this library solves and whose torsion (soft fingers) is finite, > 0 and at most 1e100."""
    if models is None:
        return None, (Model(),) * n
    if isinstance(models, (str, bytes, Model)) or not isinstance(models, Sequence):
        raise TypeError(f"models: expected a sequence of graspforce.Model, got {type(models).__name__}")
    if len(models) != n:
        raise ValueError(f"models: expected one Model per contact ({n}), got {len(models)}")
    array = np.zeros(n, _MODEL_DTYPE)
    for i, m in enumerate(models):
        if not isinstance(m, Model):
            raise TypeError(f"models[{i}]: expected a graspforce.Model, got {type(m).__name__}")
        m._check(f"models[{i}]")  # the fields of a frozen Model can still be forced
        array[i] = (_KINDS[m.kind], 0.0 if m.torsion is None else m.torsion)
    above = np.flatnonzero(array["torsion"] > _capi.MAX_MAGNITUDE)
    if len(above):
        i = above[0]
        raise ValueError(f"models[{i}]: torsion {array['torsion'][i]} is above {_capi.MAX_MAGNITUDE:g}")
    return array.ctypes.data_as(ctypes.POINTER(_capi.GfContactModel)), tuple(models)


# The C kind of each of `Model`'s kinds, and `GfContactModel` as a numpy record (the pointer of
# an array of them, which it keeps alive, is what the C functions read).
_KINDS = {"hard": ContactKind.HARD, "soft": ContactKind.SOFT, "frictionless": ContactKind.FRICTIONLESS}
_MODEL_DTYPE = np.dtype([("kind", np.uint32), ("torsion", np.float64)], align=True)
assert _MODEL_DTYPE.itemsize == ctypes.sizeof(_capi.GfContactModel)
assert _MODEL_DTYPE.fields["torsion"][1] == _capi.GfContactModel.torsion.offset


def _offsets(models: Sequence["Model"]) -> np.ndarray:
    """n + 1 offsets of the contacts' components in the flat force vector."""
    return np.concatenate([[0], np.cumsum([m.components for m in models])]).astype(np.intp)


class Solver:
    """Owns one `GfSolver` handle: the problem (contacts or a grasp matrix, options, normal-force
    limits, wrench) and the warm start of its solves.

    Every method takes the solver's lock (a re-entrant `threading.RLock`), so two Python threads
    never use the handle at once, as the C API requires. A sequence of calls that must not be
    interleaved with another thread's (set the wrench, solve, read the forces) runs inside
    `with solver.locked():`.

    A solver pickles by its inputs, so it can be sent to worker processes: the copy is a new
    handle with the same contacts or grasp matrix, options, limits and wrench, without the
    original's solution or warm start (solve it again).

    Use it as a context manager or call `close()`; a closed solver raises `GraspforceError`
    (GF_NULL_POINTER) on use.
    """

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        raise TypeError("create a Solver with Solver.from_contacts or Solver.from_grasp_matrix")

    @classmethod
    def from_contacts(
        cls,
        positions: ArrayLike,
        normals: ArrayLike,
        tangents: Optional[ArrayLike] = None,
        friction: ArrayLike = 0.5,
        options: Optional[Options] = None,
        models: Optional[Sequence["Model"]] = None,
    ) -> "Solver":
        """A solver for n contacts, in the object frame.

        positions, normals: `n x 3` (1 <= n <= 256); normals are inward and normalised by the
        library. tangents: `n x 3` first tangents, or None (rows of zeros: chosen by the library).
        friction: one coefficient for all contacts or n of them (a frictionless contact's is not
        used). options: `options(...)` or None (the defaults). models: n `Model` values
        (`Model.hard()`, `Model.soft(torsion)`, `Model.frictionless()`), or None: every contact
        hard, a point contact with friction.
        """
        array, inputs = _contacts(positions, normals, tangents, friction)
        n = len(inputs[3])
        c_models, checked = _models(models, n)
        opts = _options(options)
        if c_models is None:
            create = lambda out: _capi.lib.gf_solver_create(array, n, ctypes.byref(opts), out)  # noqa: E731
        else:
            create = lambda out: _capi.lib.gf_solver_create_with_models(  # noqa: E731
                array, c_models, n, ctypes.byref(opts), out
            )
        return cls._create(create, checked, models is not None, options, ("contacts", inputs))

    @classmethod
    def from_grasp_matrix(
        cls,
        grasp_matrix: ArrayLike,
        friction: ArrayLike,
        options: Optional[Options] = None,
        models: Optional[Sequence["Model"]] = None,
    ) -> "Solver":
        """A solver from a raw grasp matrix: friction holds the n coefficients (1 <= n <= 256),
        models the n `Model` values (None: all hard), grasp_matrix is `6 x num_forces` with each
        contact's columns in turn, as many as its model has components (hard: normal, t1, t2;
        soft: also the torsion's `[0; n]`; frictionless: the normal's)."""
        n = _count(friction, "friction", 1)
        c_models, checked = _models(models, n)
        g, mu = _grasp_matrix(grasp_matrix, friction, n, int(_offsets(checked)[-1]))
        opts = _options(options)
        if c_models is None:
            create = lambda out: _capi.lib.gf_solver_create_from_grasp_matrix(  # noqa: E731
                _doubles(g), n, _doubles(mu), ctypes.byref(opts), out
            )
        else:
            create = lambda out: _capi.lib.gf_solver_create_from_grasp_matrix_with_models(  # noqa: E731
                _doubles(g), _doubles(mu), c_models, n, ctypes.byref(opts), out
            )
        return cls._create(create, checked, models is not None, options, ("grasp_matrix", (g, mu)))

    @classmethod
    def _create(
        cls,
        create: Any,
        models: Tuple["Model", ...],
        given: bool,
        options: Optional[Options],
        geometry: Tuple[str, Any],
    ) -> "Solver":
        handle = _capi.Handle()
        status = create(ctypes.byref(handle))
        if status != Status.OK:
            raise GraspforceError(status, _capi.lib.gf_solver_last_error(None).decode())
        solver = object.__new__(cls)
        solver._handle = handle
        solver._lock = threading.RLock()
        solver._n = len(models)
        solver._models = models
        num_forces = ctypes.c_size_t()
        solver._check(_capi.lib.gf_solver_num_forces(handle, ctypes.byref(num_forces)))
        solver._num_forces = num_forces.value
        solver._offsets = _offsets(models)
        if solver._offsets[-1] != solver._num_forces:
            raise GraspforceError(
                Status.INTERNAL_ERROR,
                f"the library counts {solver._num_forces} force components, the models {solver._offsets[-1]}",
            )
        solver._inputs = {
            "geometry": geometry,
            "models": models if given else None,
            "options": options,
            "limits": None,
            "wrench": None,
        }
        return solver

    @property
    def num_contacts(self) -> int:
        """The number of contacts n, fixed at creation."""
        return self._n

    @property
    def models(self) -> Tuple["Model", ...]:
        """The contacts' models, fixed at creation (all `Model.hard()` unless given)."""
        return self._models

    @property
    def num_forces(self) -> int:
        """The length of the force vector (`gf_solver_num_forces`): every contact's components,
        summed (3 hard, 4 soft, 1 frictionless)."""
        return self._num_forces

    @property
    def offsets(self) -> np.ndarray:
        """n + 1 offsets into `forces()`: contact i's components are `forces()[offsets[i]:offsets[i+1]]`
        (`[fn, ft1, ft2]` hard, `[fn, ft1, ft2, tau]` soft, `[fn]` frictionless); the last is
        `num_forces`."""
        return self._offsets.copy()

    @contextlib.contextmanager
    def locked(self) -> Iterator["Solver"]:
        """Holds this solver's lock for a sequence of calls (other threads wait)."""
        with self._lock:
            yield self

    def close(self) -> None:
        """Releases the handle (further calls raise GF_NULL_POINTER); closing twice is harmless."""
        with self._lock:
            if self._handle:
                _capi.lib.gf_solver_destroy(self._handle)
            self._handle = _capi.Handle()

    def __enter__(self) -> "Solver":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    def __del__(self) -> None:
        if getattr(self, "_handle", None):
            self.close()

    def __getstate__(self) -> dict:
        with self._lock:
            return dict(self._inputs)

    def __setstate__(self, state: dict) -> None:
        kind, inputs = state["geometry"]
        models = state.get("models")
        if kind == "contacts":
            p, nrm, t, mu = inputs
            other = Solver.from_contacts(p, nrm, t, mu, state["options"], models)
        else:
            other = Solver.from_grasp_matrix(inputs[0], inputs[1], state["options"], models)
        if state["limits"] is not None:
            other.set_normal_force_limits(*state["limits"])
        if state["wrench"] is not None:
            other.set_wrench(state["wrench"])
        self.__dict__.update(other.__dict__)
        other._handle = _capi.Handle()  # this object owns the handle now

    def _check(self, status: int) -> None:
        if status != Status.OK:
            raise GraspforceError(status, _capi.lib.gf_solver_last_error(self._handle).decode())

    def set_wrench(self, wrench: ArrayLike) -> None:
        """The external wrench `[fx, fy, fz, tx, ty, tz]` to balance (`G f = -w`); drops the solution."""
        w = _array(wrench, (6,), "wrench")
        with self._lock:
            self._check(_capi.lib.gf_solver_set_wrench(self._handle, _doubles(w)))
            self._inputs["wrench"] = w

    def set_contacts(
        self, positions: ArrayLike, normals: ArrayLike, tangents: Optional[ArrayLike] = None, friction: ArrayLike = 0.5
    ) -> None:
        """New geometry for the same number of contacts (arguments as for `from_contacts`); keeps
        the warm start and each contact's model."""
        array, inputs = _contacts(positions, normals, tangents, friction, self._n)
        with self._lock:
            self._check(_capi.lib.gf_solver_set_contacts(self._handle, array, self._n))
            self._inputs["geometry"] = ("contacts", inputs)

    def set_grasp_matrix(self, grasp_matrix: ArrayLike, friction: ArrayLike) -> None:
        """A new `6 x num_forces` grasp matrix and n friction coefficients for the same n and
        models; keeps the warm start."""
        g, mu = _grasp_matrix(grasp_matrix, friction, self._n, self._num_forces)
        with self._lock:
            self._check(_capi.lib.gf_solver_set_grasp_matrix(self._handle, _doubles(g), self._n, _doubles(mu)))
            self._inputs["geometry"] = ("grasp_matrix", (g, mu))

    def set_normal_force_limits(self, min_forces: ArrayLike, max_forces: ArrayLike) -> None:
        """Per-contact limits `min_forces[i] <= fn_i <= max_forces[i]` (scalars apply to every
        contact; a maximum may be `math.inf`), replacing the options' uniform limits."""
        lo = _per_contact(min_forces, self._n, "min_forces")
        hi = _per_contact(max_forces, self._n, "max_forces", finite=False)
        with self._lock:
            self._check(_capi.lib.gf_solver_set_normal_force_limits(self._handle, _doubles(lo), _doubles(hi), self._n))
            self._inputs["limits"] = (lo, hi)

    def solve(self) -> Report:
        """Solves for the current wrench, warm-started; the report's `status` is the outcome
        (raises only for usage errors)."""
        report = _capi.GfReport()
        with self._lock:
            status = _capi.lib.gf_solver_solve(self._handle, ctypes.byref(report))
            if status in _USAGE_ERRORS:
                self._check(status)
        return self._report(report)

    def report(self) -> Report:
        """The report of the last solve (status NOT_SOLVED before any)."""
        report = _capi.GfReport()
        with self._lock:
            self._check(_capi.lib.gf_solver_report(self._handle, ctypes.byref(report)))
        return self._report(report)

    @staticmethod
    def _report(report: _capi.GfReport) -> Report:
        figures = {name: getattr(report, name) for name, _ in _capi.GfReport._fields_}
        figures["status"] = _status(figures["status"])
        return Report(**figures)

    def reset_warm_start(self) -> None:
        """Forgets the warm start: the next solve starts cold, as the paper's method does."""
        with self._lock:
            self._check(_capi.lib.gf_solver_reset_warm_start(self._handle))

    def _read(self, function: Any, count: int, accepted: frozenset = frozenset({Status.OK})) -> np.ndarray:
        out = np.empty(count)
        with self._lock:
            status = function(self._handle, _doubles(out), count)
            if status not in accepted:
                self._check(status)
        return out

    def forces(self, last_iterate: bool = False) -> np.ndarray:
        """The optimal forces in local contact frames as one flat array of `num_forces` values,
        contact i's at `offsets[i]:offsets[i + 1]`; raises GraspforceError unless the last solve returned OK. With
        `last_iterate`, a solve that stopped at MAX_ITERATIONS or DIVERGED gives its last iterate
        instead (not optimal; the report tells how far from it)."""
        accepted = _ITERATE_STATUSES if last_iterate else frozenset({Status.OK})
        return self._read(_capi.lib.gf_solver_forces, self._num_forces, accepted)

    def object_forces(self) -> np.ndarray:
        """The optimal forces in the object frame, `n x 3` (the force each contact applies; a soft
        finger's torsion is a moment, not part of it)."""
        return self._read(_capi.lib.gf_solver_object_forces, 3 * self._n).reshape(self._n, 3)

    def grasp_matrix(self) -> np.ndarray:
        """The `6 x num_forces` grasp matrix (columns laid out as `forces()`)."""
        count = self._num_forces
        return self._read(_capi.lib.gf_solver_grasp_matrix, 6 * count).reshape(6, count, order="F")

    def evaluate(self, forces: ArrayLike) -> Evaluation:
        """Figures of forces computed elsewhere (flat, laid out as `forces()`) against this grasp,
        wrench and friction model."""
        count = self._num_forces
        f = _array(forces, (count,), "forces")
        out = _capi.GfEvaluation()
        with self._lock:
            self._check(_capi.lib.gf_solver_evaluate(self._handle, _doubles(f), count, ctypes.byref(out)))
        return _from_c(Evaluation, out)

    def solve_sequence(self, wrenches: ArrayLike) -> Tuple[np.ndarray, list]:
        """Solves for each row of `wrenches` (`k x 6`) in order, warm-started from the previous
        one, in one C call (`gf_solver_solve_sequence`); after a solve that is not OK the next
        one starts cold. Returns `(forces, reports)`: forces `k x len(forces())`, row `j` the
        optimum of wrench `j`, its last iterate after MAX_ITERATIONS / DIVERGED, or NaN when
        the solve holds none; reports a list of k `Report`s whose `status` is each outcome.
        Afterwards the solver holds the last wrench's solution, as after a loop of `set_wrench`
        and `solve`. Raises only for usage errors (before any solve). Runs without the GIL
        (other Python threads run meanwhile); the solver's lock is held throughout."""
        raw = _asarray(wrenches, "wrenches")
        k = raw.shape[0] if raw.ndim == 2 else -1
        w = _array(raw, (k, 6) if k >= 0 else (0, 6), "wrenches")
        count = self._num_forces
        forces = np.empty((len(w), count))
        reports = (_capi.GfReport * max(len(w), 1))()
        with self._lock:
            self._check(
                _capi.lib.gf_solver_solve_sequence(
                    self._handle, _doubles(w), len(w), _doubles(forces), forces.size, reports, len(w)
                )
            )
            self._inputs["wrench"] = w[-1] if len(w) else self._inputs["wrench"]
        return forces, [self._report(reports[j]) for j in range(len(w))]

    # ---- Grasp analysis (docs/design.md §7): none of these changes the warm start, the held
    # solution or the wrench.

    def force_closure(self) -> Tuple[bool, Optional[np.ndarray]]:
        """Whether forces in the friction sets (normal-force limits ignored) resist every
        external wrench; when not, also a unit external wrench (`G f = -w`) that no such forces
        hold, the verdict's certificate (else None)."""
        closed = ctypes.c_uint32(0)
        wrench = np.zeros(6)
        with self._lock:
            self._check(_capi.lib.gf_solver_force_closure(self._handle, ctypes.byref(closed), _doubles(wrench), 6))
        return (True, None) if closed.value else (False, wrench)

    def max_wrench(self, direction: ArrayLike) -> float:
        """The largest `s >= 0` such that the external wrench `s * direction` can be held with the
        friction model and the normal-force limits (`inf` when unbounded); raises
        GraspforceError with status INFEASIBLE when no `s >= 0` can."""
        d = _array(direction, (6,), "direction")
        out = ctypes.c_double(0.0)
        with self._lock:
            self._check(_capi.lib.gf_solver_max_wrench(self._handle, _doubles(d), ctypes.byref(out)))
        return out.value

    def min_friction(self) -> float:
        """The smallest factor `k >= 0` (an infimum) on every friction coefficient that makes the
        grasp force closure; `inf` when none does."""
        out = ctypes.c_double(0.0)
        with self._lock:
            self._check(_capi.lib.gf_solver_min_friction(self._handle, ctypes.byref(out)))
        return out.value

    def epsilon_quality(self, norm: int = 0, torque_scale: float = 1.0) -> Tuple[float, float]:
        """Ferrari-Canny epsilon bounds `(lower, upper)`: the radius of the largest origin-centred
        ball in the grasp wrench space, normal forces bounded by `norm` (Quality.L1: their sum
        <= 1; Quality.LINF: each <= 1), torques divided by `torque_scale` (a length > 0); (0, 0)
        when the grasp is not force closure. Exact for pyramids (the bounds meet)."""
        n = _uint32(norm, "norm")
        t = _float(torque_scale, "torque_scale")
        lower, upper = ctypes.c_double(0.0), ctypes.c_double(0.0)
        with self._lock:
            self._check(
                _capi.lib.gf_solver_epsilon_quality(self._handle, n, t, ctypes.byref(lower), ctypes.byref(upper))
            )
        return lower.value, upper.value


def _options(options: Optional[Options]) -> _capi.GfOptions:
    if options is not None and not isinstance(options, Options):
        raise TypeError(
            f"options: expected graspforce.Options (from graspforce.options()), got {type(options).__name__}"
        )
    return (options or _DEFAULT_OPTIONS)._to_c()


@dataclasses.dataclass(frozen=True)
class BatchResult:
    """What `Batch.solve` returns for g grasps of n contacts in all.

    forces: flat, each contact's components in turn (`[fn, ft1, ft2]` hard, `[fn, ft1, ft2, tau]`
    soft, `[fn]` frictionless); grasp i's are `forces[force_offsets[i]:force_offsets[i + 1]]`,
    NaN where its solve holds none. reports: g `Report`s. statuses: g `uint32` values of
    `Status` (compare with `Status.OK`): each grasp's outcome, `INVALID_ARGUMENT` for a grasp
    whose contacts, torsions or wrench the library refused (its report is then the no-solve
    one). force_offsets: g + 1 offsets into `forces` (`3 * offsets` when every contact is hard)."""

    forces: np.ndarray
    reports: list
    statuses: np.ndarray
    force_offsets: np.ndarray


class Batch:
    """Owns one `GfBatch` handle: a thread pool that solves many grasps at once, each cold, with
    one set of options, bitwise as a new `Solver` per grasp would.

    The call into the library runs without the GIL: ctypes releases it around every call of a
    `ctypes.CDLL` library (graspforce._capi loads the library that way), so other Python threads
    run meanwhile. Every method takes the batch's lock, as `Solver` does. Use it as a context
    manager or call `close()`; a closed batch raises `GraspforceError` (GF_NULL_POINTER).

    A batch pickles by its inputs (`num_threads` as given, options): the copy is a new handle
    with its own thread pool, so a batch sent to worker processes (Dask, multiprocessing) gives
    each its own."""

    def __init__(self, num_threads: int = 0, options: Optional[Options] = None) -> None:
        """A pool of `num_threads` threads (0: the default, one per CPU or `RAYON_NUM_THREADS`;
        at most 256) solving with `options` (None: the defaults)."""
        opts = _options(options)
        handle = _capi.BatchHandle()
        threads = _uint32(num_threads, "num_threads")
        status = _capi.lib.gf_batch_create(threads, ctypes.byref(opts), ctypes.byref(handle))
        if status != Status.OK:
            raise GraspforceError(status, _capi.lib.gf_batch_last_error(None).decode())
        self._handle = handle
        self._lock = threading.RLock()
        self._inputs = {"num_threads": threads, "options": options}

    def __getstate__(self) -> dict:
        return dict(self._inputs)

    def __setstate__(self, state: dict) -> None:
        self.__init__(state["num_threads"], state["options"])

    def _check(self, status: int) -> None:
        if status != Status.OK:
            raise GraspforceError(status, _capi.lib.gf_batch_last_error(self._handle).decode())

    @property
    def num_threads(self) -> int:
        """Threads of the pool."""
        n = ctypes.c_size_t()
        with self._lock:
            self._check(_capi.lib.gf_batch_num_threads(self._handle, ctypes.byref(n)))
        return n.value

    def last_error(self) -> str:
        """The message of the last failure, or of the last `solve`'s first failed grasp."""
        with self._lock:
            return _capi.lib.gf_batch_last_error(self._handle).decode()

    def solve(
        self,
        offsets: ArrayLike,
        wrenches: ArrayLike,
        positions: ArrayLike,
        normals: ArrayLike,
        tangents: Optional[ArrayLike] = None,
        friction: ArrayLike = 0.5,
        models: Optional[Sequence["Model"]] = None,
    ) -> BatchResult:
        """Solves g grasps in parallel: grasp i has the contacts `offsets[i]:offsets[i + 1]` of
        `positions`, `normals`, `tangents` (each `n x 3`; tangents None: chosen by the library),
        `friction` (one for all or n) and `models` (n `Model` values, one per contact; None: all
        hard), and the wrench `wrenches[i]` (`g x 6`). `offsets` holds g + 1 non-negative
        integers from 0 to n, each grasp 1 to 256 contacts (else GraspforceError,
        INVALID_ARGUMENT). Arrays and models are checked as `Solver.from_contacts` checks them
        (non-finite values raise ValueError); a grasp the library refuses is its status.

        Each grasp's result is bitwise what a new `Solver` of its contacts, models and the
        batch's options computes. The call runs without the GIL, so other Python threads
        (another `Batch` included) run while it solves; this batch's lock is held throughout."""
        offs = _offsets_array(offsets)
        g = len(offs) - 1
        w = _array(wrenches, (g, 6), "wrenches")
        shape = _asarray(positions, "positions").shape
        if len(shape) != 2:
            raise ValueError(f"positions: expected shape (n, 3), got {shape}")
        n = shape[0]
        p = _array(positions, (n, 3), "positions")
        nrm = _array(normals, (n, 3), "normals")
        t = np.zeros((n, 3)) if tangents is None else _array(tangents, (n, 3), "tangents")
        mu = _per_contact(friction, n, "friction")
        c_models = None if models is None else _batch_models(models, n)
        # GfContact is 10 packed doubles: position, normal, tangent, friction.
        contacts = np.ascontiguousarray(np.concatenate([p, nrm, t, mu[:, None]], axis=1))
        assert ctypes.sizeof(_capi.GfContact) == 10 * 8
        # The library checks the offsets' values; with models it computes the force offsets
        # first (so that they, and the forces' length, come from checked offsets).
        starts = 3 * offs.astype(np.intp) if c_models is None else _force_offsets(c_models, n, offs)
        forces = np.empty(3 * n if c_models is None else int(starts[-1]))
        reports = (_capi.GfReport * max(g, 1))()
        statuses = np.empty(g, dtype=np.uint32)
        head = [self._handle, contacts.ctypes.data_as(ctypes.POINTER(_capi.GfContact))]
        tail = [
            n,
            offs.ctypes.data_as(ctypes.POINTER(ctypes.c_size_t)),
            g,
            _doubles(w),
            _doubles(forces),
            forces.size,
            reports,
            g,
            statuses.ctypes.data_as(_capi._Uint32s),
            g,
        ]
        with self._lock:
            if c_models is None:
                self._check(_capi.lib.gf_batch_solve(*head, *tail))
            else:
                self._check(_capi.lib.gf_batch_solve_with_models(*head, c_models, *tail))
        return BatchResult(forces, [Solver._report(reports[i]) for i in range(g)], statuses, starts)

    def close(self) -> None:
        """Releases the handle and its threads (further calls raise GF_NULL_POINTER)."""
        with self._lock:
            if self._handle:
                _capi.lib.gf_batch_destroy(self._handle)
            self._handle = _capi.BatchHandle()

    # A context manager closed on exit and when collected, as Solver is (its methods only call
    # `close` and read `_handle`).
    __enter__ = Solver.__enter__
    __exit__ = Solver.__exit__
    __del__ = Solver.__del__


def _offsets_array(offsets: ArrayLike) -> np.ndarray:
    """A batch's g + 1 grasp offsets as the `size_t` array C reads (values checked by the library)."""
    raw = _asarray(offsets, "offsets")
    if raw.ndim != 1 or raw.shape[0] < 1 or raw.dtype.kind not in "iu":
        raise ValueError(f"offsets: expected a 1-D integer array of g + 1 entries, got {raw.dtype} {raw.shape}")
    if (raw < 0).any():
        raise ValueError("offsets: entries must be non-negative")
    return np.array(raw, dtype=np.uintp)


def _batch_models(models: Sequence["Model"], n: int) -> Any:
    """The C array of a batch's n models, checked as `Solver.from_contacts` checks them (a
    torsion that is not finite and positive raises here, before any C call)."""
    if n == 0:
        if isinstance(models, Sequence) and len(models) == 0:
            return (_capi.GfContactModel * 1)()  # a valid pointer for no contact
        raise ValueError(f"models: expected one Model per contact (0), got {models!r}")
    return _models(models, n)[0]


def _force_offsets(c_models: Any, n: int, offs: np.ndarray) -> np.ndarray:
    g = len(offs) - 1
    out = np.empty(g + 1, dtype=np.uintp)
    status = _capi.lib.gf_batch_force_offsets(
        c_models, n, offs.ctypes.data_as(ctypes.POINTER(ctypes.c_size_t)), g,
        out.ctypes.data_as(ctypes.POINTER(ctypes.c_size_t)), g + 1,
    )
    if status != Status.OK:
        raise GraspforceError(status, _capi.lib.gf_batch_last_error(None).decode())
    return out.astype(np.intp)


def force_offsets(models: Sequence["Model"], offsets: ArrayLike) -> np.ndarray:
    """Where each grasp's forces start in `Batch.solve`'s flat forces (`gf_batch_force_offsets`):
    g + 1 entries, entry i the components of every contact before `offsets[i]` (3 hard, 4 soft,
    1 frictionless), so the last is the forces' length. `models` holds one `Model` per contact,
    `offsets` the g + 1 grasp offsets (checked as `Batch.solve` checks them)."""
    offs = _offsets_array(offsets)
    n = len(models) if isinstance(models, Sequence) else -1
    if n < 0:
        raise TypeError(f"models: expected a sequence of graspforce.Model, got {type(models).__name__}")
    return _force_offsets(_batch_models(models, n), n, offs)


# Grasp files (docs/grasp-format.md). Imported last: the module builds on Solver and options above.
from .grasps import Case, Grasp, GraspFormatError, Limits, Model, dump, dumps, load, loads  # noqa: E402

__all__ += ["Case", "Grasp", "GraspFormatError", "Limits", "Model", "dump", "dumps", "load", "loads"]
