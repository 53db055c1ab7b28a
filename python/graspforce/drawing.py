"""A 3D drawing of one grasp of a grasp file and one of its cases: the contacts, each contact's
friction cone or pyramid (the friction model of the grasp's options), the optimal forces solved
by the library and the wrench they balance.

    python -m graspforce plot grasp.json -o grasp.svg [--grasp NAME] [--case NAME]

Everything is drawn in the object frame. The contact points, frames and friction coefficients
come from the solver's grasp matrix, so a grasp given as a raw grasp matrix is drawn too: contact
i's columns `[e_k; p_i x e_k]` give its frame `E = [n t1 t2]` and `[p_i]x = T E^-1`. The cones
open from each contact along its inward normal; the forces are those the contacts apply on the
object (`Solver.object_forces()`), to one scale; the wrench's force and torque are drawn at the
origin. A frictionless contact (one column, no frame) gets no cone and is drawn at the file's
point. Needs matplotlib (`pip install 'graspforce[plot]'`).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Optional, Tuple

import numpy as np

from . import FrictionModel, Status
from .figures import pyplot, save
from .grasps import Case, Grasp

__all__ = ["contact_frames", "draw", "friction_surface"]

# Segments of a drawn exact cone.
CONE_SEGMENTS = 48


def contact_frames(grasp_matrix: np.ndarray, offsets: Optional[np.ndarray] = None) -> Tuple[np.ndarray, np.ndarray]:
    """The contact points (`n x 3`) and frames (`n x 3 x 3`, rows n, t1, t2) of a grasp matrix
    whose contact i owns the columns `offsets[i]:offsets[i + 1]` (default: 3 per contact, all
    hard): the first three of a hard or soft contact are its frame's; a frictionless contact's
    one column holds neither, its rows are NaN. ValueError if a contact's force columns are
    singular."""
    if offsets is None:
        offsets = np.arange(0, grasp_matrix.shape[1] + 1, 3)
    n = len(offsets) - 1
    positions, frames = np.full((n, 3), np.nan), np.full((n, 3, 3), np.nan)
    for i in range(n):
        a = offsets[i]
        if offsets[i + 1] - a < 3:
            continue
        forces, torques = grasp_matrix[:3, a : a + 3], grasp_matrix[3:, a : a + 3]
        if abs(np.linalg.det(forces)) < 1e-12 * max(1.0, np.abs(forces).max()) ** 3:
            raise ValueError(f"contact {i}: its force columns do not span 3D, no frame to draw")
        cross = torques @ np.linalg.inv(forces)
        skew = (cross - cross.T) / 2  # [p]x, up to round-off
        positions[i] = skew[2, 1], skew[0, 2], skew[1, 0]
        frames[i] = forces.T
    return positions, frames


def friction_surface(frame: np.ndarray, mu: float, model: int, faces: int, height: float) -> np.ndarray:
    """The rim of contact's friction cone or pyramid at `height` along its normal, `k x 3` in the
    object frame relative to the contact point: a circle of radius `mu height` for the exact
    cone; for a pyramid its edges (between face k's direction theta_k = 2 pi k / m and the
    next), at `mu' height / cos(pi/m)`, with `mu' = mu` (outer) or `mu cos(pi/m)` (inner)."""
    normal, t1, t2 = frame / np.linalg.norm(frame, axis=1, keepdims=True)
    if model == FrictionModel.EXACT_CONE:
        angles = 2 * np.pi * np.arange(CONE_SEGMENTS) / CONE_SEGMENTS
        radius = np.full(CONE_SEGMENTS, mu * height)
    else:
        angles = 2 * np.pi * (np.arange(faces) + 0.5) / faces
        face_mu = mu if model == FrictionModel.OUTER_PYRAMID else mu * math.cos(math.pi / faces)
        radius = np.full(faces, face_mu * height / math.cos(math.pi / faces))
    return height * normal + radius[:, None] * (np.cos(angles)[:, None] * t1 + np.sin(angles)[:, None] * t2)


def draw(grasp: Grasp, case: Case):
    """The figure of `grasp` under `case`'s wrench (solved on a new solver)."""
    plt = pyplot()
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    settings = grasp.settings()
    with grasp.solver() as solver:
        solver.set_wrench(case.wrench)
        report = solver.solve()
        positions, frames = contact_frames(solver.grasp_matrix(), solver.offsets)
        # A frictionless contact has no frame (its cone is not drawn); its point is the file's.
        cones = [m.kind != "frictionless" for m in grasp.models]
        if not all(cones):
            if grasp.positions is None:
                raise ValueError(f"{grasp.name}: a grasp matrix holds no point for a frictionless contact")
            positions = np.array(grasp.positions, dtype=float)
        forces = solver.object_forces() if report.status == Status.OK else None
    # The view holds the contacts and the origin (where the wrench is drawn).
    points = np.vstack([positions, np.zeros((1, 3))])
    span = np.ptp(points, axis=0).max()
    size = span if span > 0 else 1.0
    height = 0.3 * size  # the drawn cones' length

    fig = plt.figure(figsize=(7.5, 6.5))
    ax = fig.add_subplot(projection="3d")
    model_name = {0: "outer pyramid", 1: "inner pyramid", 2: "exact cone"}[settings.friction_model]
    if settings.friction_model != FrictionModel.EXACT_CONE:
        model_name += f", m = {settings.pyramid_faces}"
    for i, (p, frame, mu) in enumerate(zip(positions, frames, grasp.friction)):
        if not cones[i]:
            ax.text(*p, f"  {i + 1}", fontsize=9)
            continue
        rim = p + friction_surface(frame, mu, settings.friction_model, settings.pyramid_faces, height)
        sides = [[p, rim[k], rim[(k + 1) % len(rim)]] for k in range(len(rim))]
        edges = 0.0 if settings.friction_model == FrictionModel.EXACT_CONE else 0.4  # a pyramid shows its edges
        ax.add_collection3d(Poly3DCollection(sides, facecolor="#9ecae1", edgecolor="#3182bd", linewidth=edges, alpha=0.35))
        ax.text(*p, f"  {i + 1}", fontsize=9)
    ax.scatter(*positions.T, color="black", s=20, label="contacts")
    if forces is not None:
        largest = np.linalg.norm(forces, axis=1).max()
        scale = 1.5 * height / largest if largest > 0 else 0.0
        ax.quiver(*positions.T, *(scale * forces).T, color="#d62728", linewidth=2, arrow_length_ratio=0.15,
                  label=f"optimal forces (||f|| = {report.force_norm:.4g})")
    wrench = np.asarray(case.wrench)
    for part, colour, label in ((wrench[:3], "#2ca02c", "wrench force"), (wrench[3:], "#9467bd", "wrench torque")):
        magnitude = np.linalg.norm(part)
        if magnitude > 0:
            ax.quiver(0, 0, 0, *(0.6 * size * part / magnitude), color=colour, linewidth=2, arrow_length_ratio=0.15,
                      label=f"{label}, magnitude {magnitude:.3g}")
    centre = (points.max(axis=0) + points.min(axis=0)) / 2
    reach = 0.9 * size
    ax.set(xlim=(centre[0] - reach, centre[0] + reach), ylim=(centre[1] - reach, centre[1] + reach),
           zlim=(centre[2] - reach, centre[2] + reach), xlabel="x", ylabel="y", zlabel="z")
    ax.set_box_aspect((1, 1, 1))
    verdict = "optimal" if report.status == Status.OK else f"no forces: {Status(report.status).name.lower()}"
    ax.set_title(f"{grasp.name}/{case.name}: {model_name}; {verdict}", fontsize=10)
    ax.legend(fontsize=8, loc="upper left")
    return fig


def plot(grasp: Grasp, case: Case, path: Path) -> None:
    """Draws `grasp` under `case` and writes it to `path` (format from its suffix)."""
    save(draw(grasp, case), path)
