"""The Figure 6 script (graspforce.figures): its values against the paper's Table 1 for both
methods, bit for bit against the Rust API (examples/figure6_values.rs), and the images it writes."""

import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ElementTree

import numpy as np
import pytest

from graspforce import figures
from paper import ROOT

# The paper's Table 1 (as tests/paper.rs holds it): rotation step of 100, printed forces, printed
# norm. The paper printed its early-stopped dual gradient to 4 decimals, hence 1.5e-3.
TABLE1 = [
    (0, [0.4918, -0.1476, 0.0, -0.0001, 0.0000, 0.0, 0.4921, -0.1476, 0.0], 0.7265),
    (25, [0.9763, 0.2930, 0.0, 1.4582, -0.4375, 0.0, 0.7472, -0.2242, 0.0], 1.9913),
    (50, [-0.0001, 0.0000, 0.0, 0.9999, 0.0000, 0.0, -0.0001, 0.0000, 0.0], 0.9999),
    (75, [0.7471, -0.2242, 0.0, 1.4582, 0.4375, 0.0, 0.9763, 0.2930, 0.0], 1.9913),
]
TABLE1_TOLERANCE = 1.5e-3

TURNS = {method: figures.example3(method) for method in figures.METHODS}


@pytest.mark.parametrize("mode", ["warm", "cold"])
@pytest.mark.parametrize("method", list(figures.METHODS))
def test_figure6_values_agree_with_table1(method, mode):
    turn = TURNS[method]
    for k, printed, norm in TABLE1:
        worst = np.max(np.abs(turn.forces[mode][k] - printed))
        assert worst < TABLE1_TOLERANCE, f"{method} {mode} step {k}: {turn.forces[mode][k]}"
        assert abs(turn.force_norms[mode][k] - norm) < TABLE1_TOLERANCE
    # The plotted normal forces are the forces' first components.
    assert np.array_equal(turn.normal_forces(mode), turn.forces[mode][:, [0, 3, 6]])


def test_warm_starts_save_iterations():
    for turn in TURNS.values():
        assert turn.iterations["warm"].sum() < turn.iterations["cold"].sum()
    assert TURNS["exact"].iterations["warm"].max() <= 3


def rust_values():
    """examples/figure6_values.rs's output: (method, mode) -> (iterations, norms, forces)."""
    cargo = os.environ.get("CARGO", "cargo")
    run = subprocess.run(
        [cargo, "run", "--quiet", "--release", "--example", "figure6_values", "--manifest-path", str(ROOT / "Cargo.toml")],
        capture_output=True,
        text=True,
    )
    assert run.returncode == 0, run.stderr
    values = {}
    for line in run.stdout.splitlines():
        method, mode, k, iterations, norm, *forces = line.split()
        its, norms, rows = values.setdefault((method, mode), ([], [], []))
        assert int(k) == len(its)
        its.append(int(iterations))
        norms.append(float(norm))
        rows.append([float(f) for f in forces])
    return values


@pytest.mark.skipif(
    shutil.which(os.environ.get("CARGO", "cargo")) is None or not (ROOT / "examples" / "figure6_values.rs").exists(),
    reason="needs cargo and the repository's sources (the wheel's test environment has no Rust toolchain)",
)
def test_figure6_values_equal_the_rust_api_bit_for_bit():
    values = rust_values()
    assert sorted(values) == sorted((m, mode) for m in figures.METHODS for mode in ("warm", "cold"))
    for (method, mode), (iterations, norms, forces) in values.items():
        turn = TURNS[method]
        assert len(iterations) == figures.STEPS
        # {:?} is the shortest text that reads back to the same double, and float() reads it
        # correctly rounded: equal floats are equal bits.
        assert np.array_equal(turn.forces[mode], np.array(forces)), f"{method} {mode}"
        assert np.array_equal(turn.force_norms[mode], np.array(norms)), f"{method} {mode}"
        assert list(turn.iterations[mode]) == iterations, f"{method} {mode}"


def test_the_script_writes_png_and_svg(tmp_path):
    run = subprocess.run(
        [sys.executable, "-m", "graspforce.figures", "figure6", "-o", str(tmp_path / "out")],
        capture_output=True,
        text=True,
    )
    assert run.returncode == 0, run.stderr
    png, svg = tmp_path / "out" / "figure6.png", tmp_path / "out" / "figure6.svg"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 50_000
    root = ElementTree.parse(svg).getroot()
    assert root.tag == "{http://www.w3.org/2000/svg}svg" and svg.stat().st_size > 50_000
    # Four panels: each an axes group of matplotlib's SVG.
    assert sum(1 for g in root.iter("{http://www.w3.org/2000/svg}g") if g.get("id", "").startswith("axes_")) == 4


def test_the_figure_is_committed_and_shown_in_the_readme():
    committed = ROOT / "docs" / "figures"
    assert (committed / "figure6.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "docs/figures/figure6.png" in (ROOT / "README.md").read_text()


def test_the_package_and_the_values_need_no_matplotlib(tmp_path):
    code = (
        "import sys; sys.modules['matplotlib'] = None\n"
        "import graspforce, graspforce.figures as f\n"
        "assert len(f.example3('exact').iterations['warm']) == 100\n"
        "try:\n    f.pyplot()\nexcept ImportError as e:\n    print(e)\n"
        "import graspforce.cli\n"
        "assert graspforce.cli.main(['figure6', '-o', sys.argv[1]]) == 1\n"
    )
    run = subprocess.run([sys.executable, "-c", code, str(tmp_path)], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    assert "pip install 'graspforce[plot]'" in run.stdout
    assert run.stderr.startswith("graspforce figure6: graspforce's pictures need matplotlib")
    assert not list(tmp_path.iterdir())
