"""graspforce._capi against include/graspforce.h: the structs (field names, order and types), the
enumerations (names and values), the constants and the functions (names, parameter and return
types). The header is generated from the Rust sources, so a change of the C ABI that the ctypes
declarations do not follow fails here."""

import ctypes
import re

import pytest

import graspforce as gf
from graspforce import _capi
from paper import ROOT

HEADER = (ROOT / "include" / "graspforce.h").read_text()
CODE = re.sub(r"/\*.*?\*/|//[^\n]*", "", HEADER, flags=re.S)  # without comments

SCALARS = {
    "double": ctypes.c_double,
    "uint32_t": ctypes.c_uint32,
    "size_t": ctypes.c_size_t,
    "GfStatus": ctypes.c_uint32,
}


def c_type(text):
    """The ctypes type of a C type as the header spells it (None for void)."""
    text = " ".join(text.replace("const", " ").replace("*", " * ").split())
    stars = text.count("*")
    base = text.replace("*", "").strip().removeprefix("struct ").strip()
    if base == "char" and stars == 1:
        return ctypes.c_char_p
    if base in ("GfSolver", "GfBatch"):
        base_type, stars = _capi.Handle, stars - 1  # the opaque handles are void pointers
    elif base == "void":
        return None
    else:
        base_type = SCALARS.get(base) or _capi.STRUCTS[base]
    for _ in range(stars):
        base_type = ctypes.POINTER(base_type)
    return base_type


def header_structs():
    found = {}
    for name, body, alias in re.findall(r"typedef struct (\w+) \{(.*?)\} (\w+);", CODE, re.S):
        assert name == alias
        fields = []
        for ctype, field, length in re.findall(r"(\w+) (\w+)(?:\[(\d+)\])?;", body):
            t = SCALARS[ctype]
            fields.append((field, t * int(length) if length else t))
        found[name] = fields
    return found


def header_enums():
    found = {}
    for name, body in re.findall(r"enum (\w+)\s*(?:#if.*?#endif)?\s*\{(.*?)\};", CODE, re.S):
        found[name] = {k: int(v) for k, v in re.findall(r"(\w+) = (\d+),", body)}
    return found


def header_functions():
    found = {}
    for ret, name, params in re.findall(r"^([\w ]+?\**)\s*(gf_\w+)\(([^)]*)\);", CODE, re.M):
        # Each parameter without its name; (void) is none.
        types = [re.sub(r"\w+$", "", p.strip()) for p in params.split(",") if p.strip() != "void"]
        found[name] = (c_type(ret), [c_type(t) for t in types])
    return found


def describe(t):
    """A ctypes type as a comparable value: pointers and arrays by what they hold."""
    if t is None:
        return "void"
    if t in (ctypes.c_char_p, ctypes.c_void_p):
        return t.__name__
    if issubclass(t, ctypes._Pointer):
        return ("pointer", describe(t._type_))
    if issubclass(t, ctypes.Array):
        return ("array", describe(t._type_), t._length_)
    if issubclass(t, ctypes.Structure):
        return ("struct", t.__name__)
    return ("scalar", t._type_, ctypes.sizeof(t))


def same_ctype(a, b):
    return describe(a) == describe(b)


def test_the_parser_sees_the_whole_header():
    assert set(header_structs()) == {"GfOptions", "GfContact", "GfReport", "GfEvaluation", "GfContactModel"}
    assert set(header_enums()) == {"GfStatus", "GfFrictionModel", "GfMethod", "GfQuality", "GfContactKind"}
    assert set(header_functions()) == set(re.findall(r"\b(gf_\w+)\(", CODE))


@pytest.mark.parametrize("name", sorted(header_structs()))
def test_struct_fields_names_order_and_types(name):
    declared = _capi.STRUCTS[name]._fields_
    expected = header_structs()[name]
    assert [f for f, _ in declared] == [f for f, _ in expected]
    for (field, ours), (_, theirs) in zip(declared, expected):
        assert same_ctype(ours, theirs), f"{name}.{field}"


def test_enumerations_names_and_values():
    enums = header_enums()
    assert set(enums) == set(_capi.ENUM_PREFIXES)
    for c_name, (py_enum, prefix) in _capi.ENUM_PREFIXES.items():
        assert {prefix + m.name: int(m) for m in py_enum} == enums[c_name], c_name


def test_constants():
    defines = dict(re.findall(r"#define (GF_MAX_\w+) (\S+)", CODE))
    assert int(defines["GF_MAX_CONTACTS"]) == _capi.MAX_CONTACTS
    assert int(defines["GF_MAX_PYRAMID_FACES"]) == _capi.MAX_PYRAMID_FACES
    assert float(defines["GF_MAX_MAGNITUDE"]) == _capi.MAX_MAGNITUDE
    assert int(defines["GF_MAX_THREADS"]) == _capi.MAX_THREADS
    assert int(defines["GF_MAX_BATCH_SIZE"]) == _capi.MAX_BATCH_SIZE
    assert re.search(r'#define GF_VERSION "([^"]+)"', CODE).group(1) == gf.__version__


def test_functions_names_and_signatures():
    functions = header_functions()
    assert set(functions) == set(_capi.SIGNATURES)
    for name, (ret, params) in functions.items():
        our_ret, our_params = _capi.SIGNATURES[name]
        assert same_ctype(our_ret, ret), f"{name} returns"
        assert len(our_params) == len(params), name
        for i, (ours, theirs) in enumerate(zip(our_params, params)):
            assert same_ctype(ours, theirs), f"{name} parameter {i}"


def test_the_options_dataclass_has_the_struct_fields():
    import dataclasses

    assert [f.name for f in dataclasses.fields(gf.Options)] == [f for f, _ in _capi.GfOptions._fields_]
    assert [f.name for f in dataclasses.fields(gf.Report)] == [f for f, _ in _capi.GfReport._fields_]
    assert [f.name for f in dataclasses.fields(gf.Evaluation)] == [f for f, _ in _capi.GfEvaluation._fields_]
