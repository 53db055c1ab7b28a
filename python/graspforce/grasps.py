"""Grasp files: the JSON grasp format of docs/grasp-format.md, read and written.

A file holds grasps; each grasp is its geometry (contacts, or a raw grasp matrix), friction,
contact models, normal-force limits, solver options and the cases (wrenches and what a solve must
answer) to run on it. `load`/`loads` read a file into a list of `Grasp` values, `dump`/`dumps`
write one, and `Grasp.solver()` builds the `graspforce.Solver` the grasp describes.

Every rule of the format is checked both ways: `format` and `version`, unknown and duplicate keys,
the type and count of every value, unique names, `null` as the only spelling of an unbounded
maximum (read as `math.inf`), no other non-finite number (the tokens `NaN`/`Infinity` and numbers
that overflow a double are refused on read; NaN and infinities are refused on write). A violation
raises `GraspFormatError`, a `ValueError` whose message starts with the path of the offending
value, `grasp/case/key` as the format names cases (`report_contacts/contacts/1/friction: ...`).

Contact models: the format defines hard, soft and frictionless contacts, and the library solves
all three (`_SUPPORTED_MODELS`, the one place that decides which kinds are accepted; a kind it
does not hold is refused with a message, never skipped). `Grasp.solver()` passes the models to
the solver. A frictionless contact may omit `friction` (the solver ignores it): its coefficient
is then NaN in `Grasp.friction`, and not written back. The file's free-text `description` is not
kept by `load`; `dumps` takes one to write.
"""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import Options, Solver, options as library_options
from ._capi import MAX_PYRAMID_FACES, FrictionModel, Method, Status

__all__ = ["Case", "Grasp", "GraspFormatError", "Limits", "Model", "dump", "dumps", "load", "loads"]

FORMAT = "graspforce-grasps"
VERSION = 1

# The format's names of the enumerations (docs/grasp-format.md, OPTIONS and Case).
FRICTION_MODELS = {
    "outer_pyramid": FrictionModel.OUTER_PYRAMID,
    "inner_pyramid": FrictionModel.INNER_PYRAMID,
    "exact_cone": FrictionModel.EXACT_CONE,
}
METHODS = {"exact": Method.EXACT, "dual_gradient": Method.DUAL_GRADIENT}
STATUSES = {"optimal": Status.OK, "infeasible": Status.INFEASIBLE}

# Each model kind: its other keys and its number of force components.
_MODEL_KINDS = {"hard": ((), 3), "soft": (("torsion",), 4), "frictionless": ((), 1)}
# The kinds this library version solves; a file with another kind is refused.
_SUPPORTED_MODELS = frozenset({"hard", "soft", "frictionless"})

_DOCUMENT_KEYS = ("format", "version", "description", "grasps")
_GRASP_KEYS = ("name", "contacts", "grasp_matrix", "friction", "models", "normal_force_limits", "options", "cases")
_CONTACT_KEYS = ("position", "normal", "tangent", "friction", "model")
_CASE_KEYS = ("name", "wrench", "expect")
_EXPECT_KEYS = ("status", "force_norm", "forces", "tolerance")
# OPTIONS: key -> kind of value.
_OPTION_KINDS = {
    "friction_model": FRICTION_MODELS,
    "pyramid_faces": (3, MAX_PYRAMID_FACES),
    "method": METHODS,
    "step_size": float,
    "tolerance": float,
    "max_iterations": (1, 2**32 - 1),
}


class GraspFormatError(ValueError):
    """A grasp file, or a `Grasp` value, that breaks a rule of docs/grasp-format.md; the message
    starts with the path of the value (`grasp/case/key`)."""


def _fail(where: str, message: str) -> GraspFormatError:
    return GraspFormatError(f"{where}: {message}")


# ----------------------------------------------------------------------------------------------
# Checked values (shared by reading and by the constructors)
# ----------------------------------------------------------------------------------------------


def _number(value: Any, where: str) -> float:
    """A finite real number (JSON numbers; bool is not one)."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise _fail(where, f"expected a number, found {value!r}")
    if not math.isfinite(value):
        raise _fail(where, f"expected a finite number, found {value!r}")
    return float(value)


def _integer(value: Any, bounds: Tuple[int, int], where: str) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise _fail(where, f"expected an integer, found {value!r}")
    if not bounds[0] <= value <= bounds[1]:
        raise _fail(where, f"{value} is outside {bounds[0]}..={bounds[1]}")
    return int(value)


def _name(value: Any, where: str) -> str:
    if not isinstance(value, str) or not value:
        raise _fail(where, f"expected a non-empty string, found {value!r}")
    return value


def _vectors(value: Any, shape: Tuple[int, ...], where: str) -> np.ndarray:
    """A float64 array of exactly `shape` whose every entry is a finite number."""
    array = np.array(value, dtype=object) if not isinstance(value, np.ndarray) else value
    if array.shape != shape:
        raise _fail(where, f"expected shape {shape} (lists of numbers), found {np.shape(array)}")
    return np.array([_number(x, where) for x in array.ravel()], dtype=np.float64).reshape(shape)


def _set(value: Any, field: str, content: Any) -> None:
    """Sets a field of a frozen dataclass while it checks itself (in __post_init__)."""
    object.__setattr__(value, field, content)


def _unique(names: Iterable[str], where: str, what: str) -> None:
    seen = set()
    for name in names:
        if name in seen:
            raise _fail(where, f"two {what} named {name!r}")
        seen.add(name)


@dataclasses.dataclass(frozen=True)
class Model:
    """A contact's force model: `kind` "hard" (3 components), "soft" (4; `torsion` gamma > 0) or
    "frictionless" (1). Also the argument of `Solver.from_contacts(..., models=...)`,
    `Solver.from_grasp_matrix` and `Batch.solve`; `Model.hard()`, `Model.soft(torsion)` and
    `Model.frictionless()` build each kind."""

    kind: str = "hard"
    torsion: Optional[float] = None

    def __post_init__(self) -> None:
        self._check("model")

    def _check(self, where: str) -> None:
        """The format's rules first, then whether this library version solves the kind."""
        if not isinstance(self.kind, str) or self.kind not in _MODEL_KINDS:
            raise _fail(where, f"unknown contact model {self.kind!r} (one of {sorted(_MODEL_KINDS)})")
        if (self.torsion is not None) != ("torsion" in _MODEL_KINDS[self.kind][0]):
            raise _fail(where, f"torsion is {'required' if self.torsion is None else 'undefined'} for a {self.kind} contact")
        if self.torsion is not None and not _number(self.torsion, f"{where}/torsion") > 0:
            raise _fail(f"{where}/torsion", "must be > 0")
        if self.kind not in _SUPPORTED_MODELS:
            raise _fail(
                where,
                f"contact model {self.kind!r} is not supported by this version of graspforce "
                f"(it solves {', '.join(sorted(_SUPPORTED_MODELS))} contacts)",
            )

    @classmethod
    def hard(cls) -> "Model":
        """A point contact with friction: `[fn, ft1, ft2]`."""
        return cls("hard")

    @classmethod
    def soft(cls, torsion: float) -> "Model":
        """A soft finger of torsion `gamma` (a length, > 0): `[fn, ft1, ft2, tau]`, `tau` the
        moment about the inward normal."""
        return cls("soft", torsion)

    @classmethod
    def frictionless(cls) -> "Model":
        """A push without friction: `[fn]`, `fn >= 0`."""
        return cls("frictionless")

    @property
    def components(self) -> int:
        """The number of force components of a contact of this model."""
        return _MODEL_KINDS[self.kind][1]

    @classmethod
    def _read(cls, obj: Any, where: str) -> "Model":
        kind = _object(obj, ("kind", "torsion"), where).get("kind")
        if not isinstance(kind, str) or kind not in _MODEL_KINDS:
            raise _fail(f"{where}/kind", f"unknown contact model {kind!r} (one of {sorted(_MODEL_KINDS)})")
        _object(obj, ("kind",) + _MODEL_KINDS[kind][0], where)
        model = object.__new__(cls)
        _set(model, "kind", kind)
        _set(model, "torsion", obj.get("torsion"))
        model._check(where)
        return model

    def _json(self) -> Dict[str, Any]:
        out: Dict[str, Any] = {"kind": self.kind}
        if self.torsion is not None:
            out["torsion"] = float(self.torsion)
        return out


HARD = Model()

LimitValue = Union[float, np.ndarray]


@dataclasses.dataclass(frozen=True, eq=False)
class Limits:
    """Normal-force limits `min <= fn <= max`: each one number for every contact or an array with
    one per contact; `max` may be `math.inf` (unbounded, `null` in the file)."""

    min: LimitValue = 0.0
    max: LimitValue = math.inf

    @property
    def per_contact(self) -> bool:
        """True when either bound is given per contact (set with `Solver.set_normal_force_limits`);
        False for uniform limits (the options' `min_normal_force`/`max_normal_force`)."""
        return isinstance(self.min, np.ndarray) or isinstance(self.max, np.ndarray)

    def arrays(self, n: int) -> Tuple[np.ndarray, np.ndarray]:
        """Both bounds as arrays of n values."""
        return tuple(np.broadcast_to(np.asarray(b, dtype=np.float64), (n,)).copy() for b in (self.min, self.max))

    def _checked(self, n: int, where: str) -> "Limits":
        def bound(value: Any, unbounded: bool, key: str) -> LimitValue:
            path = f"{where}/{key}"
            if isinstance(value, (list, tuple, np.ndarray)):
                if len(value) != n:
                    raise _fail(path, f"expected one value per contact ({n}), found {len(value)}")
                return np.array([bound(x, unbounded, key) for x in value], dtype=np.float64)
            if value is None or (unbounded and isinstance(value, float) and value == math.inf):
                if not unbounded:
                    raise _fail(path, "min is never null (it defaults to 0)")
                return math.inf
            return _number(value, path)

        return Limits(bound(self.min, False, "min"), bound(self.max, True, "max"))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Limits) and all(
            np.array_equal(a, b) and isinstance(a, np.ndarray) == isinstance(b, np.ndarray)
            for a, b in ((self.min, other.min), (self.max, other.max))
        )

    def _json(self) -> Dict[str, Any]:
        def write(value: LimitValue) -> Any:
            if isinstance(value, np.ndarray):
                return [write(float(x)) for x in value]
            return None if value == math.inf else float(value)

        return {"min": write(self.min), "max": write(self.max)}


@dataclasses.dataclass(frozen=True, eq=False)
class Case:
    """A wrench `[fx, fy, fz, tx, ty, tz]` to balance and what its solve must answer: `status`
    `Status.OK` (optimal) or `Status.INFEASIBLE`; for an optimal case optionally the expected
    `force_norm` and/or local `forces` (flat, laid out as `Solver.forces()`), both within the
    absolute `tolerance`, which is required with them."""

    name: str
    wrench: np.ndarray
    status: Status = Status.OK
    force_norm: Optional[float] = None
    forces: Optional[np.ndarray] = None
    tolerance: Optional[float] = None

    def __post_init__(self) -> None:
        self._check("case", None)

    def _check(self, grasp: str, components: Optional[int]) -> None:
        where = f"{grasp}/{_name(self.name, f'{grasp}/name')}"
        _set(self, "wrench", _vectors(self.wrench, (6,), f"{where}/wrench"))
        if self.status not in STATUSES.values():
            raise _fail(f"{where}/expect/status", f"expected optimal or infeasible, found {self.status!r}")
        _set(self, "status", Status(self.status))
        figures = self.force_norm is not None or self.forces is not None
        if figures and self.status != Status.OK:
            raise _fail(f"{where}/expect", "an infeasible case has neither force_norm nor forces")
        if figures != (self.tolerance is not None):
            raise _fail(f"{where}/expect/tolerance", "required with force_norm or forces, and only with them")
        if self.force_norm is not None:
            _set(self, "force_norm", _number(self.force_norm, f"{where}/expect/force_norm"))
        if self.tolerance is not None:
            _set(self, "tolerance", _number(self.tolerance, f"{where}/expect/tolerance"))
        if self.forces is not None:
            count = np.size(self.forces) if components is None else components
            _set(self, "forces", _vectors(self.forces, (count,), f"{where}/expect/forces"))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Case) and _fields_equal(self, other)

    @classmethod
    def _read(cls, obj: Any, grasp: str, index: int) -> "Case":
        """The case as the file gives it, unchecked: the grasp checks it against its layout."""
        where = _path(obj, f"{grasp}/cases/{index}", grasp)
        _object(obj, _CASE_KEYS, where)
        _required(obj, ("name", "wrench", "expect"), where)
        expect = _object(obj["expect"], _EXPECT_KEYS, f"{where}/expect")
        _required(expect, ("status",), f"{where}/expect")
        case = object.__new__(cls)
        values = {
            "name": obj["name"],
            "wrench": obj["wrench"],
            "status": _named(STATUSES, expect["status"], f"{where}/expect/status"),
            "force_norm": expect.get("force_norm"),
            "forces": expect.get("forces"),
            "tolerance": expect.get("tolerance"),
        }
        for key, value in values.items():
            _set(case, key, value)
        return case

    def _json(self, grasp: str) -> Dict[str, Any]:
        where = f"{grasp}/{self.name}"
        expect: Dict[str, Any] = {"status": _spelling(STATUSES, self.status)}
        if self.force_norm is not None:
            expect["force_norm"] = _write_number(self.force_norm, f"{where}/expect/force_norm")
        if self.forces is not None:
            expect["forces"] = _write_numbers(self.forces, f"{where}/expect/forces")
        if self.tolerance is not None:
            expect["tolerance"] = _write_number(self.tolerance, f"{where}/expect/tolerance")
        return {"name": self.name, "wrench": _write_numbers(self.wrench, f"{where}/wrench"), "expect": expect}


@dataclasses.dataclass(frozen=True, eq=False)
class Grasp:
    """One grasp of a file. Give either contacts (`positions` and `normals`, `n x 3` each, and
    optionally `tangents`, rows of zeros letting the library choose) or `grasp_matrix` (`6 x
    columns`, column j the wrench of force component j, contact by contact); `friction` holds the
    n coefficients. `models`: one `Model` per contact (default all hard). `limits`: `Limits` or
    None (`fn >= 0`, unbounded). `options`: the format's OPTIONS in library values
    (`friction_model=FrictionModel.EXACT_CONE`, `pyramid_faces=12`, ...); omitted keys take the
    library's defaults. `cases`: at least one `Case`, solved in order on one solver.

    Arrays are copied and checked at construction; a rule broken raises `GraspFormatError`."""

    name: str
    friction: np.ndarray
    cases: Tuple[Case, ...]
    positions: Optional[np.ndarray] = None
    normals: Optional[np.ndarray] = None
    tangents: Optional[np.ndarray] = None
    grasp_matrix: Optional[np.ndarray] = None
    models: Optional[Tuple[Model, ...]] = None
    limits: Optional[Limits] = None
    options: Mapping[str, Any] = dataclasses.field(default_factory=dict)

    def __post_init__(self) -> None:
        where = _name(self.name, "grasp/name")
        if (self.positions is None) == (self.grasp_matrix is None):
            raise _fail(where, "give either contacts (positions, normals) or grasp_matrix")
        friction = np.array(self.friction, dtype=object)
        if friction.ndim != 1 or len(friction) == 0:
            raise _fail(f"{where}/friction", f"expected one coefficient per contact, found shape {friction.shape}")
        n = len(friction)
        models = (HARD,) * n if self.models is None else tuple(self.models)
        if len(models) != n or not all(isinstance(m, Model) for m in models):
            raise _fail(f"{where}/models", f"expected one Model per contact ({n})")
        _set(self, "models", models)
        # A frictionless contact's coefficient may be absent (None or NaN): kept as NaN.
        absent = np.array([m.kind == "frictionless" and _absent(mu) for m, mu in zip(models, friction)])
        _set(self, "friction", _vectors(np.where(absent, 1.0, friction), (n,), f"{where}/friction"))
        self.friction[absent] = math.nan
        if not (self.friction[~absent] > 0).all():
            raise _fail(f"{where}/friction", f"mu must be > 0, found {self.friction[~absent].min()}")
        if self.positions is not None:
            if self.normals is None:
                raise _fail(f"{where}/contacts", "normals are required with positions")
            _set(self, "positions", _vectors(self.positions, (n, 3), f"{where}/contacts/position"))
            _set(self, "normals", _vectors(self.normals, (n, 3), f"{where}/contacts/normal"))
            tangents = np.zeros((n, 3)) if self.tangents is None else self.tangents
            _set(self, "tangents", _vectors(tangents, (n, 3), f"{where}/contacts/tangent"))
            zero = np.flatnonzero(~self.normals.any(axis=1))
            if len(zero):
                raise _fail(f"{where}/contacts/{zero[0]}/normal", "a normal needs a non-zero length")
        else:
            if self.normals is not None or self.tangents is not None:
                raise _fail(where, "normals and tangents belong to contacts, not to a grasp matrix")
            columns = sum(m.components for m in models)
            _set(self, "grasp_matrix", _vectors(self.grasp_matrix, (6, columns), f"{where}/grasp_matrix"))
        if self.limits is not None:
            if not isinstance(self.limits, Limits):
                raise _fail(f"{where}/normal_force_limits", "expected a graspforce.Limits")
            _set(self, "limits", self.limits._checked(n, f"{where}/normal_force_limits"))
        _set(self, "options", _checked_options(self.options, f"{where}/options"))
        cases = tuple(self.cases)
        if not cases or not all(isinstance(c, Case) for c in cases):
            raise _fail(f"{where}/cases", "a grasp needs a non-empty list of Case")
        _unique((c.name for c in cases), f"{where}/cases", "cases")
        components = self.components
        for case in cases:
            case._check(where, components)
        _set(self, "cases", cases)

    @property
    def num_contacts(self) -> int:
        """The number of contacts n."""
        return len(self.friction)

    @property
    def components(self) -> int:
        """The length of the force vector (the sum of the contacts' components)."""
        return sum(m.components for m in self.models)

    def case(self, name: str) -> Case:
        """The case called `name` (KeyError if none)."""
        for case in self.cases:
            if case.name == name:
                return case
        raise KeyError(f"{self.name}: no case {name!r} (cases: {', '.join(c.name for c in self.cases)})")

    def settings(self) -> Options:
        """The solver options: the library's defaults with the grasp's options and, when they
        are uniform, its normal-force limits."""
        changes = dict(self.options)
        if self.limits is not None and not self.limits.per_contact:
            changes["min_normal_force"], changes["max_normal_force"] = float(self.limits.min), float(self.limits.max)
        return library_options(**changes)

    def solver(self) -> Solver:
        """A new `Solver` of this grasp: its geometry, friction, contact models, options and limits
        (per-contact limits set with `set_normal_force_limits`); no wrench set yet."""
        models = None if all(m == HARD for m in self.models) else self.models
        # An absent coefficient (frictionless contacts only) is not read by the library.
        friction = np.where(np.isnan(self.friction), 1.0, self.friction)
        if self.positions is not None:
            solver = Solver.from_contacts(self.positions, self.normals, self.tangents, friction, self.settings(), models)
        else:
            solver = Solver.from_grasp_matrix(self.grasp_matrix, friction, self.settings(), models)
        if self.limits is not None and self.limits.per_contact:
            solver.set_normal_force_limits(*self.limits.arrays(self.num_contacts))
        return solver

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Grasp) and _fields_equal(self, other)

    @classmethod
    def _read(cls, obj: Any, index: int) -> "Grasp":
        where = _path(obj, f"grasps/{index}")
        _object(obj, _GRASP_KEYS, where)
        _required(obj, ("name", "cases"), where)
        _name(obj["name"], f"{where}/name")
        if ("contacts" in obj) == ("grasp_matrix" in obj):
            raise _fail(where, "exactly one of contacts and grasp_matrix")
        values: Dict[str, Any] = {"name": where}
        if "contacts" in obj:
            for key in ("friction", "models"):
                if key in obj:
                    raise _fail(f"{where}/{key}", "only with grasp_matrix (a contact has its own)")
            contacts = [_read_contact(c, f"{where}/contacts/{i}") for i, c in enumerate(_list(obj["contacts"], f"{where}/contacts"))]
            if not contacts:
                raise _fail(f"{where}/contacts", "a grasp needs at least one contact")
            for key, column in zip(("positions", "normals", "tangents", "friction", "models"), zip(*contacts)):
                values[key] = list(column)
        else:
            _required(obj, ("friction",), where)
            values["friction"] = _list(obj["friction"], f"{where}/friction")
            values["grasp_matrix"] = np.array(_list(obj["grasp_matrix"], f"{where}/grasp_matrix"), dtype=object).T
            if "models" in obj:
                models = _list(obj["models"], f"{where}/models")
                values["models"] = [Model._read(m, f"{where}/models/{i}") for i, m in enumerate(models)]
        if "normal_force_limits" in obj:
            limits = _object(obj["normal_force_limits"], ("min", "max"), f"{where}/normal_force_limits")
            if "min" in limits and limits["min"] is None:
                raise _fail(f"{where}/normal_force_limits/min", "min is never null (it defaults to 0)")
            values["limits"] = Limits(limits.get("min", 0.0), limits.get("max"))
        values["options"] = _read_options(obj.get("options", {}), f"{where}/options")
        values["cases"] = [Case._read(c, where, i) for i, c in enumerate(_list(obj["cases"], f"{where}/cases"))]
        return cls(**values)

    def _json(self) -> Dict[str, Any]:
        where = self.name
        out: Dict[str, Any] = {"name": self.name}
        hard = all(m == HARD for m in self.models)
        if self.positions is not None:
            out["contacts"] = []
            for i, (p, nrm, t, mu, model) in enumerate(
                zip(self.positions, self.normals, self.tangents, self.friction, self.models)
            ):
                at = f"{where}/contacts/{i}"
                contact = {
                    "position": _write_numbers(p, f"{at}/position"),
                    "normal": _write_numbers(nrm, f"{at}/normal"),
                    "tangent": _write_numbers(t, f"{at}/tangent"),
                }
                if not (model.kind == "frictionless" and math.isnan(mu)):
                    contact["friction"] = _write_number(mu, f"{at}/friction")
                if not hard:
                    contact["model"] = model._json()
                out["contacts"].append(contact)
        else:
            out["grasp_matrix"] = [_write_numbers(col, f"{where}/grasp_matrix") for col in self.grasp_matrix.T]
            out["friction"] = _write_numbers(self.friction, f"{where}/friction")
            if not hard:
                out["models"] = [m._json() for m in self.models]
        if self.limits is not None:
            out["normal_force_limits"] = self.limits._json()
        if self.options:
            out["options"] = {key: _write_option(key, value) for key, value in self.options.items()}
        out["cases"] = [c._json(where) for c in self.cases]
        return out


def _absent(value: Any) -> bool:
    """No friction coefficient: None, or NaN (how a `Grasp` keeps an absent one)."""
    return value is None or (isinstance(value, (float, np.floating)) and math.isnan(value))


def _fields_equal(a: Any, b: Any) -> bool:
    for field in dataclasses.fields(a):
        x, y = getattr(a, field.name), getattr(b, field.name)
        if isinstance(x, np.ndarray) or isinstance(y, np.ndarray):
            # NaN: an absent friction coefficient, equal to another.
            same = isinstance(x, np.ndarray) and isinstance(y, np.ndarray) and x.shape == y.shape
            if not (same and np.array_equal(x, y, equal_nan=x.dtype.kind == "f" and y.dtype.kind == "f")):
                return False
        elif x != y:
            return False
    return True


def _checked_options(options: Mapping[str, Any], where: str) -> Dict[str, Any]:
    if not isinstance(options, Mapping):
        raise _fail(where, f"expected a mapping of OPTIONS, found {type(options).__name__}")
    _object(dict(options), tuple(_OPTION_KINDS), where)
    out: Dict[str, Any] = {}
    for key, value in options.items():
        kind = _OPTION_KINDS[key]
        if isinstance(kind, dict):
            if isinstance(value, bool) or value not in kind.values():
                raise _fail(f"{where}/{key}", f"expected one of {sorted(kind)}, found {value!r}")
            out[key] = type(next(iter(kind.values())))(value)
        elif kind is float:
            out[key] = _number(value, f"{where}/{key}")
        else:
            out[key] = _integer(value, kind, f"{where}/{key}")
    return out


# ----------------------------------------------------------------------------------------------
# Reading
# ----------------------------------------------------------------------------------------------


def _object(obj: Any, keys: Sequence[str], where: str) -> Dict[str, Any]:
    """obj is an object with no key outside keys (a misspelt key is an error, not a default)."""
    if not isinstance(obj, dict):
        raise _fail(where, f"expected an object, found {type(obj).__name__}")
    unknown = sorted(set(obj) - set(keys))
    if unknown:
        raise _fail(f"{where}/{unknown[0]}", f"unknown key (known: {', '.join(keys)})")
    return obj


def _path(obj: Any, fallback: str, parent: Optional[str] = None) -> str:
    """The path of a named object: its name (under `parent`) when it has a usable one."""
    name = obj.get("name") if isinstance(obj, dict) else None
    if not isinstance(name, str) or not name:
        return fallback
    return name if parent is None else f"{parent}/{name}"


def _required(obj: Dict[str, Any], keys: Sequence[str], where: str) -> None:
    for key in keys:
        if key not in obj:
            raise _fail(f"{where}/{key}", "required key missing")


def _list(value: Any, where: str) -> list:
    if not isinstance(value, list):
        raise _fail(where, f"expected a list, found {type(value).__name__}")
    return value


def _named(names: Mapping[str, Any], value: Any, where: str) -> Any:
    if not isinstance(value, str) or value not in names:
        raise _fail(where, f"expected one of {sorted(names)}, found {value!r}")
    return names[value]


def _spelling(names: Mapping[str, Any], value: Any) -> str:
    return next(name for name, v in names.items() if v == value)


def _read_contact(obj: Any, where: str) -> Tuple[Any, Any, Any, Any, Model]:
    _object(obj, _CONTACT_KEYS, where)
    _required(obj, ("position", "normal"), where)
    model = Model._read(obj["model"], f"{where}/model") if "model" in obj else HARD
    if "friction" not in obj and model.kind != "frictionless":
        raise _fail(f"{where}/friction", f"required for a {model.kind} contact")
    return (
        _vectors(obj["position"], (3,), f"{where}/position"),
        _vectors(obj["normal"], (3,), f"{where}/normal"),
        _vectors(obj.get("tangent", [0.0, 0.0, 0.0]), (3,), f"{where}/tangent"),
        _number(obj["friction"], f"{where}/friction") if "friction" in obj else math.nan,
        model,
    )


def _read_options(obj: Any, where: str) -> Dict[str, Any]:
    _object(obj, tuple(_OPTION_KINDS), where)
    return {
        key: _named(kind, value, f"{where}/{key}") if isinstance(kind, dict) else value
        for key, value in obj.items()
        for kind in (_OPTION_KINDS[key],)
    }


def _refuse_constant(token: str) -> float:
    raise GraspFormatError(f"file: {token} is not a JSON number (an unbounded max is null)")


def _finite_float(text: str) -> float:
    value = float(text)
    if not math.isfinite(value):
        raise GraspFormatError(f"file: the number {text} overflows a double")
    return value


def _no_duplicate_keys(pairs: List[Tuple[str, Any]]) -> Dict[str, Any]:
    out: Dict[str, Any] = {}
    for key, value in pairs:
        if key in out:
            raise GraspFormatError(f"file: the key {key!r} appears twice in one object")
        out[key] = value
    return out


def loads(text: str) -> List[Grasp]:
    """The grasps of a grasp file's text, in file order (`GraspFormatError` if it breaks a rule
    of the format; `json.JSONDecodeError`, also a ValueError, if it is not JSON)."""
    document = json.loads(
        text, parse_constant=_refuse_constant, parse_float=_finite_float, object_pairs_hook=_no_duplicate_keys
    )
    _object(document, _DOCUMENT_KEYS, "file")
    _required(document, ("format", "version", "grasps"), "file")
    if document["format"] != FORMAT:
        raise _fail("file/format", f"expected {FORMAT!r}, found {document['format']!r}")
    if isinstance(document["version"], bool) or document["version"] != VERSION:
        raise _fail("file/version", f"this reader knows version {VERSION}, found {document['version']!r}")
    if "description" in document and not isinstance(document["description"], str):
        raise _fail("file/description", "expected a string")
    grasps = [Grasp._read(g, i) for i, g in enumerate(_list(document["grasps"], "file/grasps"))]
    _unique((g.name for g in grasps), "file/grasps", "grasps")
    return grasps


def load(path: Union[str, Path]) -> List[Grasp]:
    """The grasps of the grasp file at `path` (see `loads`)."""
    return loads(Path(path).read_text())


# ----------------------------------------------------------------------------------------------
# Writing
# ----------------------------------------------------------------------------------------------


def _write_number(value: Any, where: str) -> float:
    if not math.isfinite(value):
        raise _fail(where, f"{value} cannot be written: JSON has no NaN or infinity")
    return float(value)


def _write_numbers(values: np.ndarray, where: str) -> List[float]:
    return [_write_number(x, where) for x in values]


def _write_option(key: str, value: Any) -> Any:
    kind = _OPTION_KINDS[key]
    return _spelling(kind, value) if isinstance(kind, dict) else value


def _layout(value: Any, depth: int) -> str:
    """JSON text: objects and lists holding objects one entry a line, indented by two spaces;
    any other list on one line. allow_nan=False: no NaN or infinity ever reaches the text."""
    inner = "  " * (depth + 1)
    if isinstance(value, dict):
        entries = [f"{inner}{json.dumps(key)}: {_layout(item, depth + 1)}" for key, item in value.items()]
    elif isinstance(value, list) and any(isinstance(item, dict) for item in value):
        entries = [inner + _layout(item, depth + 1) for item in value]
    else:
        return json.dumps(value, allow_nan=False)
    brackets = "{}" if isinstance(value, dict) else "[]"
    return brackets[0] + "\n" + ",\n".join(entries) + "\n" + "  " * depth + brackets[1]


def dumps(grasps: Sequence[Grasp], description: Optional[str] = None) -> str:
    """The grasp file text of `grasps` (numbers in their shortest round-trip form; an unbounded
    max written null). Raises `GraspFormatError` for a non-finite number or repeated names."""
    grasps = list(grasps)
    if not grasps or not all(isinstance(g, Grasp) for g in grasps):
        raise _fail("file/grasps", "expected a non-empty sequence of Grasp")
    _unique((g.name for g in grasps), "file/grasps", "grasps")
    document: Dict[str, Any] = {"format": FORMAT, "version": VERSION}
    if description is not None:
        document["description"] = description
    document["grasps"] = [g._json() for g in grasps]
    return _layout(document, 0) + "\n"


def dump(grasps: Sequence[Grasp], path: Union[str, Path], description: Optional[str] = None) -> None:
    """Writes `dumps(grasps, description)` to the file at `path`."""
    Path(path).write_text(dumps(grasps, description))
