"""The paper's Figure 6 reproduced: Example 3's three normal forces over one turn, beside the
iterations of each step, warm and cold, for the exact method and the paper's dual gradient.

    python -m graspforce.figures figure6 -o docs/figures/     # figure6.png and figure6.svg

Example 3 turns the wrench `(cos a, sin a, 0, 0, 0, 0)`, `a = 2 pi k / 100`, once in 100 steps
on the paper's three-finger grasp (mu 0.3, outer pyramid m = 12). Warm: one solver along the
turn (fresh at step 0), each step starting from the previous one's solution, as the paper
initialises its multipliers; cold: `reset_warm_start` before every step. `example3()` computes
the values (numpy only); drawing needs matplotlib (`pip install graspforce[plot]`).
"""

from __future__ import annotations

import dataclasses
import math
import sys
from pathlib import Path
from typing import Dict, List, Sequence, Tuple

import numpy as np

from . import Method, Options, Solver, Status, options

__all__ = ["METHODS", "PAPER_GRASP_MATRIX", "Example3", "example3", "figure6", "write_figure6"]

_S3 = math.sqrt(3.0)
# The paper's grasp matrix with exact entries (6 x 9, column 3i + k is contact i's component
# normal, t1, t2; contact 3's frame is the paper's left-handed one).
PAPER_GRASP_MATRIX = np.array(
    [
        [-_S3 / 2, 0.5, 0, 1, 0, 0, -_S3 / 2, 0.5, 0],
        [-0.5, -_S3 / 2, 0, 0, 1, 0, 0.5, _S3 / 2, 0],
        [0, 0, 1, 0, 0, 1, 0, 0, 1],
        [0, 0, 1.5 * _S3, 0, 0, 0, 0, 0, -1.5 * _S3],
        [0, 0, -0.5, 0, 0, 1, 0, 0, -0.5],
        [2, -_S3, 0, 0, -1, 0, -2, _S3, 0],
    ],
    dtype=np.float64,
)
PAPER_FRICTION = 0.3
STEPS = 100

# The two methods of the figure: the library's default (the exact optimum of the pyramid) and
# the paper's dual gradient with its step alpha = 0.7 and tolerance eps = 1e-4.
METHODS: Dict[str, Tuple[str, Options]] = {
    "exact": ("exact method", options()),
    "dual_gradient": ("dual gradient (paper: alpha 0.7, eps 1e-4)",
                      options(method=Method.DUAL_GRADIENT, step_size=0.7, tolerance=1e-4)),
}


@dataclasses.dataclass(frozen=True)
class Example3:
    """One method's turn: `forces[mode]` is `STEPS x 9` (`[fn, ft1, ft2]` per finger),
    `force_norms[mode]` and `iterations[mode]` have one entry per step; mode "warm" or "cold"."""

    method: str
    forces: Dict[str, np.ndarray]
    force_norms: Dict[str, np.ndarray]
    iterations: Dict[str, np.ndarray]

    @property
    def angles(self) -> np.ndarray:
        """The rotation `a` of each step, in radians."""
        return 2.0 * np.pi * np.arange(STEPS) / STEPS

    def normal_forces(self, mode: str) -> np.ndarray:
        """`STEPS x 3`: each finger's normal force at each step."""
        return self.forces[mode][:, 0::3]


def wrench(k: int) -> List[float]:
    """Example 3's wrench at step k."""
    a = 2.0 * math.pi * k / STEPS
    return [math.cos(a), math.sin(a), 0.0, 0.0, 0.0, 0.0]


def example3(method: str) -> Example3:
    """The turn solved by `method` (a key of `METHODS`), warm and cold; every step must be optimal."""
    opts = METHODS[method][1]
    forces, norms, iterations = {}, {}, {}
    for mode in ("warm", "cold"):
        rows, norm, its = [], [], []
        with Solver.from_grasp_matrix(PAPER_GRASP_MATRIX, [PAPER_FRICTION] * 3, opts) as solver:
            for k in range(STEPS):
                if mode == "cold":
                    solver.reset_warm_start()
                solver.set_wrench(wrench(k))
                report = solver.solve()
                if report.status != Status.OK:
                    raise RuntimeError(f"Example 3, {method} {mode}, step {k}: {report}")
                rows.append(solver.forces())
                norm.append(report.force_norm)
                its.append(report.iterations)
        forces[mode], norms[mode], iterations[mode] = np.array(rows), np.array(norm), np.array(its)
    return Example3(method, forces, norms, iterations)


def pyplot():
    """matplotlib's pyplot on the non-interactive Agg backend, or ImportError saying how to get it."""
    try:
        import matplotlib
    except ImportError:
        raise ImportError("graspforce's pictures need matplotlib: pip install 'graspforce[plot]'") from None
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    # Reproducible SVG: fixed element ids, and no date in the metadata (see save()).
    matplotlib.rcParams["svg.hashsalt"] = "graspforce"
    return plt


def save(figure, path: Path) -> None:
    """Writes the figure in the format of the path's suffix, without a creation date, so the
    same figure gives the same file."""
    metadata = {"Date": None} if path.suffix == ".svg" else {}
    figure.savefig(path, metadata=metadata, bbox_inches="tight")


FINGERS = ("finger 1", "finger 2", "finger 3")
COLOURS = ("#1f77b4", "#d62728", "#2ca02c")


def figure6(turns: Sequence[Example3]):
    """The figure: one row per method, normal forces against the rotation on the left (warm
    solid, cold dotted), iterations per step on the right (warm and cold; a log scale when
    they reach the hundreds)."""
    plt = pyplot()
    fig, axes = plt.subplots(len(turns), 2, figsize=(11, 3.6 * len(turns)), squeeze=False,
                             gridspec_kw={"width_ratios": [3, 2]})
    for (forces_ax, iterations_ax), turn in zip(axes, turns):
        degrees = np.degrees(turn.angles)
        title = METHODS[turn.method][0]
        for finger, colour, warm, cold in zip(FINGERS, COLOURS, turn.normal_forces("warm").T,
                                              turn.normal_forces("cold").T):
            forces_ax.plot(degrees, warm, color=colour, label=finger)
            forces_ax.plot(degrees, cold, color=colour, linestyle=":", linewidth=2)
        forces_ax.plot([], [], color="grey", linestyle=":", linewidth=2, label="cold")
        forces_ax.set_title(f"Example 3, {title}: normal forces", fontsize=10)
        forces_ax.set_xlabel("rotation a (degrees)")
        forces_ax.set_ylabel("normal force fn")
        forces_ax.set_xticks(range(0, 361, 45))
        forces_ax.grid(alpha=0.3)
        forces_ax.set_ylim(-0.05, 2.0)
        forces_ax.legend(fontsize=8, loc="upper center", ncol=4)
        for mode, style in (("warm", "-"), ("cold", "--")):
            its = turn.iterations[mode]
            iterations_ax.step(degrees, its, where="mid", linestyle=style,
                               label=f"{mode}: mean {its.mean():.1f}, max {its.max()}")
        # The dual gradient's counts span decades; the exact method's are a handful (0 when warm).
        if max(turn.iterations["cold"].max(), turn.iterations["warm"].max()) > 100:
            iterations_ax.set_yscale("log")
        iterations_ax.set_title(f"{title}: iterations per step", fontsize=10)
        iterations_ax.set_xlabel("rotation a (degrees)")
        iterations_ax.set_ylabel("iterations")
        iterations_ax.set_xticks(range(0, 361, 90))
        iterations_ax.grid(alpha=0.3, which="both")
        iterations_ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def write_figure6(directory: Path) -> List[Path]:
    """Computes both methods' turns and writes figure6.png and figure6.svg into `directory`."""
    fig = figure6([example3(method) for method in METHODS])
    directory.mkdir(parents=True, exist_ok=True)
    paths = [directory / "figure6.png", directory / "figure6.svg"]
    for path in paths:
        save(fig, path)
    return paths


if __name__ == "__main__":
    from .cli import main

    sys.exit(main())
