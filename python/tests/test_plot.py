"""`python -m graspforce plot`: the drawing of a grasp file's grasp (graspforce.drawing), its
geometry recovered from the grasp matrix, the friction surfaces it draws, the files it writes
and its exit status for bad input."""

import json
import math
import subprocess
import sys
import xml.etree.ElementTree as ElementTree

import numpy as np
import pytest

import graspforce as gf
from graspforce.drawing import contact_frames, friction_surface
from graspforce.figures import PAPER_GRASP_MATRIX
from paper import NORMALS, POSITIONS, TANGENTS
from test_vectors import VECTORS


def test_contact_frames_recover_the_paper_geometry_from_its_grasp_matrix():
    positions, frames = contact_frames(PAPER_GRASP_MATRIX)
    assert np.max(np.abs(positions - POSITIONS)) < 1e-14
    assert np.max(np.abs(frames[:, 0] - NORMALS)) == 0 and np.max(np.abs(frames[:, 1] - TANGENTS)) == 0
    with pytest.raises(ValueError, match="contact 0"):
        contact_frames(np.zeros((6, 3)))


@pytest.mark.parametrize("model", list(gf.FrictionModel))
@pytest.mark.parametrize("faces", [3, 4, 12])
def test_friction_surfaces_are_the_models_rims(model, faces):
    mu, height = 0.3, 2.0
    frame = np.array([NORMALS[0], TANGENTS[0], np.cross(NORMALS[0], TANGENTS[0])])
    rim = friction_surface(3.0 * frame, mu, model, faces, height)  # any frame length
    fn, t1, t2 = (rim @ frame.T).T
    assert np.allclose(fn, height, rtol=0, atol=1e-14)
    tangential = np.hypot(t1, t2)
    if model == gf.FrictionModel.EXACT_CONE:
        assert np.allclose(tangential, mu * height, rtol=1e-14, atol=0)
        return
    # A pyramid's rim points are its edges: each on two faces, with no face violated.
    face_mu = mu if model == gf.FrictionModel.OUTER_PYRAMID else mu * math.cos(math.pi / faces)
    theta = 2 * math.pi * np.arange(faces) / faces
    rows = np.cos(theta)[:, None] * t1 + np.sin(theta)[:, None] * t2 - face_mu * fn
    assert len(rim) == faces and np.max(rows) < 1e-14
    assert np.all(np.sum(np.abs(rows) < 1e-14, axis=0) == 2)
    if model == gf.FrictionModel.INNER_PYRAMID:
        assert np.allclose(tangential, mu * height, rtol=1e-14, atol=0)


def plot(*args):
    return subprocess.run([sys.executable, "-m", "graspforce", "plot", *map(str, args)], capture_output=True, text=True)


@pytest.mark.parametrize(
    "grasp, case",
    [("report_contacts", "ex2"), ("report_grasp_matrix_cone", "ex2"), ("palm_n5_cone", None), ("table", "lift")],
)
def test_plot_writes_an_svg_of_a_vectors_grasp(tmp_path, grasp, case):
    out = tmp_path / "grasp.svg"
    run = plot(VECTORS, "-o", out, "--grasp", grasp, *(["--case", case] if case else []))
    assert run.returncode == 0, run.stderr
    assert f"{grasp}/{case or ''}" in run.stdout
    root = ElementTree.parse(out).getroot()
    assert root.tag == "{http://www.w3.org/2000/svg}svg"
    assert out.stat().st_size > 20_000
    text = out.read_text()
    assert "infeasible" in text if case == "lift" else "optimal forces" in text


def test_plot_writes_a_png_of_the_first_grasp(tmp_path):
    out = tmp_path / "grasp.png"
    run = plot(VECTORS, "-o", out)
    assert run.returncode == 0, run.stderr
    assert "report_grasp_matrix/ex1" in run.stdout
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and out.stat().st_size > 20_000


def bad_file(tmp_path):
    document = json.loads(VECTORS.read_text())
    document["grasps"][1]["contacts"][0]["frixion"] = 0.3
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(document))
    return path


@pytest.mark.parametrize(
    "make, extra, message",
    [
        (bad_file, [], "report_contacts/contacts/0/frixion: unknown key"),
        (lambda tmp: tmp / "missing.json", [], "No such file"),
        (lambda tmp: VECTORS, ["--grasp", "nope"], "no grasp 'nope'"),
        (lambda tmp: VECTORS, ["--grasp", "table", "--case", "nope"], "table: no case 'nope'"),
    ],
)
def test_plot_exits_2_with_a_message_for_bad_input(tmp_path, make, extra, message):
    path = make(tmp_path)
    out = tmp_path / "out.svg"
    run = plot(path, "-o", out, *extra)
    assert run.returncode == 2
    assert run.stderr.startswith(f"graspforce plot: {path}: ") and message in run.stderr
    assert not out.exists()
