"""Grasp analysis through the package (docs/design.md §7): force closure with its certificate,
max_wrench and min_friction against closed forms, bad directions, and the held solution left alone."""

import math

import numpy as np
import pytest

import graspforce as gf
from paper import EX1, EX2, solved, solver

MODELS = [
    gf.options(friction_model=gf.FrictionModel.OUTER_PYRAMID, pyramid_faces=4),
    gf.options(friction_model=gf.FrictionModel.INNER_PYRAMID, pyramid_faces=12),
    gf.options(friction_model=gf.FrictionModel.EXACT_CONE),
]


def face_mu(opts, mu):
    if opts.friction_model == gf.FrictionModel.INNER_PYRAMID:
        return mu * math.cos(math.pi / opts.pyramid_faces)
    return mu


def tilted(a, mu, opts):
    """Three contacts at 120 degrees on the unit circle, normals at the centre turned by `a`."""
    phi = 2 * math.pi * np.arange(3) / 3
    positions = np.stack([np.cos(phi), np.sin(phi), np.zeros(3)], axis=1)
    normals = -np.stack([np.cos(phi + a), np.sin(phi + a), np.zeros(3)], axis=1)
    tangents = np.stack([-normals[:, 1], normals[:, 0], np.zeros(3)], axis=1)
    return gf.Solver.from_contacts(positions, normals, tangents, mu, opts)


@pytest.mark.parametrize("opts", MODELS)
def test_report_grasp_is_force_closure_and_needs_no_friction(opts):
    s = solver(opts)
    assert s.force_closure() == (True, None)
    # Normal forces (1, sqrt 3, 1) squeeze: closure for every k > 0, an infimum 0.
    assert s.min_friction() == 0.0
    assert s.max_wrench(EX2) == math.inf


@pytest.mark.parametrize("opts", MODELS)
def test_two_fingers_are_open_along_their_axis_moment(opts):
    s = gf.Solver.from_contacts([[1, 0, 0], [-1, 0, 0]], [[-1, 0, 0], [1, 0, 0]], None, 0.8, opts)
    closed, w = s.force_closure()
    assert not closed and w.shape == (6,)
    assert abs(w[3]) == pytest.approx(1.0, abs=1e-12)
    assert s.min_friction() == math.inf
    s.set_normal_force_limits([0.0, 0.0], [2.0, 2.0])
    assert s.max_wrench([-1, 0, 0, 0, 0, 0]) == pytest.approx(2.0, abs=1e-12)
    s.set_normal_force_limits([1.0, 0.0], [2.0, 0.5])
    with pytest.raises(gf.GraspforceError) as e:
        s.max_wrench([0, 0, 0, 1, 0, 0])
    assert e.value.status == gf.Status.INFEASIBLE


@pytest.mark.parametrize("opts", MODELS)
@pytest.mark.parametrize("a, mu", [(0.2, 0.5), (0.6, 0.9)])
def test_tilted_normals_need_tan_a_over_mu(opts, a, mu):
    s = tilted(a, mu, opts)
    expected = math.tan(a) / face_mu(opts, mu)
    assert s.min_friction() == pytest.approx(expected, rel=1e-9)
    assert s.force_closure()[0] == (expected < 1.0)


def test_bad_directions():
    s = solver()
    with pytest.raises(ValueError):
        s.max_wrench([math.nan, 0, 0, 0, 0, 0])
    with pytest.raises(ValueError):
        s.max_wrench([0, 0, 1])
    with pytest.raises(gf.GraspforceError) as e:
        s.max_wrench([0, 0, 0, 0, 0, 0])
    assert e.value.status == gf.Status.INVALID_ARGUMENT


def test_analysis_leaves_the_held_solution():
    s, report = solved(EX2)
    held = s.forces()
    s.force_closure()
    s.min_friction()
    s.max_wrench(EX1)
    assert np.array_equal(s.forces(), held)


@pytest.mark.parametrize("opts", MODELS)
def test_epsilon_orders_the_norms_and_is_zero_without_closure(opts):
    s = solver(opts)
    lo1, hi1 = s.epsilon_quality(gf.Quality.L1, 1.0)
    loi, hii = s.epsilon_quality(gf.Quality.LINF, 1.0)
    # The L1 space lies inside the L-infinity one.
    assert 0 < lo1 <= hi1 <= hii * (1 + 1e-12) and loi <= hii
    if opts.friction_model != gf.FrictionModel.EXACT_CONE:
        assert hi1 - lo1 <= 1e-12 * hi1
    fingers = gf.Solver.from_contacts([[1, 0, 0], [-1, 0, 0]], [[-1, 0, 0], [1, 0, 0]], None, 0.8, opts)
    assert fingers.epsilon_quality(gf.Quality.L1, 1.0) == (0.0, 0.0)


def test_epsilon_bad_arguments():
    s = solver()
    for norm, scale in [(2, 1.0), (0, 0.0), (0, -1.0), (0, math.nan), (1, math.inf)]:
        with pytest.raises(gf.GraspforceError) as e:
            s.epsilon_quality(norm, scale)
        assert e.value.status == gf.Status.INVALID_ARGUMENT
    with pytest.raises(ValueError):
        s.epsilon_quality(-1, 1.0)
