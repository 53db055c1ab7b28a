// Contact models (docs/design.md section 8) through the C++ wrapper against the harness's own
// model: the grasp matrix with torsion columns and frictionless single columns, the soft pinch's
// closed forms, seeded random mixed grasps through every check of the hard contacts, and
// frictionless grasps against an independent nonnegative least squares.
#include "harness.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

namespace gftest {
namespace {

constexpr double kPi = 3.14159265358979323846;

GfContactModel hard() { return GfContactModel{GF_CONTACT_HARD, 0.0}; }
GfContactModel soft(double gamma) { return GfContactModel{GF_CONTACT_SOFT, gamma}; }
GfContactModel frictionless() { return GfContactModel{GF_CONTACT_FRICTIONLESS, 0.0}; }

GfContact contact_at(const Eigen::Vector3d& p, const Eigen::Vector3d& n, double mu) {
  GfContact c{};
  for (int k = 0; k < 3; ++k) {
    c.position[k] = p[k];
    c.normal[k] = n[k];
  }
  c.friction = mu;
  return c;
}

Eigen::Vector3d random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  return Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
}

/** A contact on the unit sphere with a roughly inward, not unit normal and a random or zero tangent. */
GfContact random_contact(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const Eigen::Vector3d p = random_unit(rng);
  GfContact c = contact_at(p, (0.3 * random_unit(rng) - p).normalized() * (0.5 + 1.5 * uniform(rng)),
                           0.2 + 0.8 * uniform(rng));
  if (uniform(rng) < 0.5) {
    const Eigen::Vector3d t = random_unit(rng);
    std::copy(t.data(), t.data() + 3, c.tangent);
  }
  return c;
}

GfContactModel random_model(std::mt19937_64& rng) {
  switch (std::uniform_int_distribution<int>(0, 2)(rng)) {
    case 0:
      return hard();
    case 1:
      return soft(std::uniform_real_distribution<double>(0.01, 0.3)(rng));
    default:
      return frictionless();
  }
}

TEST(ModelGraspMatrix, TorsionAndFrictionlessColumnsMatchTheHarness) {
  std::mt19937_64 rng(14);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<GfContact> contacts;
    std::vector<GfContactModel> models;
    for (int i = 0; i < 5; ++i) {
      contacts.push_back(random_contact(rng));
      models.push_back(random_model(rng));
    }
    const graspforce::Solver solver = graspforce::Solver::with_models(contacts, models);
    const Grasp own = grasp_matrix(contacts, models);
    ASSERT_EQ(solver.num_forces(), static_cast<std::size_t>(own.cols())) << "trial " << trial;
    const std::vector<double> lib = solver.grasp_matrix();
    const Eigen::Map<const Grasp> g(lib.data(), 6, own.cols());
    ASSERT_LE((g - own).cwiseAbs().maxCoeff(), 1e-12) << "trial " << trial;
    // The raw-matrix constructor with the same models takes the same matrix verbatim.
    std::vector<double> friction;
    for (const GfContact& c : contacts) {
      friction.push_back(c.friction);
    }
    const graspforce::Solver raw =
        graspforce::Solver::from_grasp_matrix_with_models(lib.data(), friction.data(), models.data(), 5);
    ASSERT_EQ(raw.grasp_matrix(), lib) << "trial " << trial;
  }
}

// --- The soft pinch: two soft fingers on the x axis, normals inward (docs/design.md section 8) ---

constexpr double kMu = 0.5;
constexpr double kGamma = 0.02;

std::vector<GfContact> pinch() {
  return {contact_at({-1.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, kMu), contact_at({1.0, 0.0, 0.0}, {-1.0, 0.0, 0.0}, kMu)};
}

GfOptions pinch_options(uint32_t friction_model, double min_fn, double max_fn) {
  GfOptions o = gf_options_default();
  o.friction_model = friction_model;
  o.pyramid_faces = 12;
  o.min_normal_force = min_fn;
  o.max_normal_force = max_fn;
  return o;
}

/** The pinch under a moment T about x alone: the report, and the forces when held. */
Solution twist(const std::vector<GfContactModel>& models, const GfOptions& options, double moment) {
  graspforce::Solver solver = graspforce::Solver::with_models(pinch(), models, options);
  solver.set_wrench(std::array<double, 6>{0.0, 0.0, 0.0, moment, 0.0, 0.0});
  return library_solve(solver, objective_scale({kMu, kMu}, models));
}

/**
 * Least force for a moment T with each squeeze at least F_min: fn = max(F_min, |T| / (2 gamma)) on
 * both fingers, tau = -T/2 on the finger whose normal is +x and +T/2 on the other, no tangential
 * force. The elliptic model and the outer pyramid (whose pure-torsion faces are exact) agree.
 */
void expect_pinch_closed_form(const Solution& s, double moment, double min_fn) {
  ASSERT_EQ(s.report.status, GF_OK) << gf_status_string(s.report.status);
  const double fn = std::max(min_fn, std::abs(moment) / (2.0 * kGamma));
  Vec want(8);
  want << fn, 0.0, 0.0, -moment / 2.0, fn, 0.0, 0.0, moment / 2.0;
  EXPECT_LE((*s.forces - want).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + fn)) << s.forces->transpose();
  const double tau_scaled = kMu * moment / 2.0 / kGamma;
  EXPECT_NEAR(s.report.force_norm, std::sqrt(2.0 * (fn * fn + tau_scaled * tau_scaled)), 1e-9 * (1.0 + fn));
}

TEST(SoftPinch, LeastForceForAMomentIsTOver2GammaAndHalfTheMomentEach) {
  const std::vector<GfContactModel> models{soft(kGamma), soft(kGamma)};
  for (const uint32_t model : {GF_FRICTION_MODEL_EXACT_CONE, GF_FRICTION_MODEL_OUTER_PYRAMID}) {
    for (const double moment : {0.03, -0.01, 1e-4, 2.5}) {
      SCOPED_TRACE(::testing::Message() << "friction model " << model << ", T = " << moment);
      expect_pinch_closed_form(twist(models, pinch_options(model, 0.0, INFINITY), moment), moment, 0.0);
    }
  }
}

TEST(SoftPinch, ASqueezeFHoldsAMomentUpTo2GammaF) {
  const std::vector<GfContactModel> models{soft(kGamma), soft(kGamma)};
  for (const double f : {0.5, 1.5, 40.0}) {
    const double limit = 2.0 * kGamma * f;
    SCOPED_TRACE(::testing::Message() << "F = " << f);
    // Squeezed with at least F: moments below 2 gamma F keep fn = F; a moment at the edge too.
    for (const double moment : {0.3 * limit, -0.999 * limit}) {
      expect_pinch_closed_form(twist(models, pinch_options(GF_FRICTION_MODEL_EXACT_CONE, f, INFINITY), moment), moment, f);
    }
    // Squeezed with at most F: up to 2 gamma F is held, beyond it is not.
    const GfOptions at_most = pinch_options(GF_FRICTION_MODEL_EXACT_CONE, 0.0, f);
    expect_pinch_closed_form(twist(models, at_most, 0.999 * limit), 0.999 * limit, 0.0);
    EXPECT_EQ(twist(models, at_most, 1.001 * limit).report.status, GF_INFEASIBLE);
    EXPECT_EQ(twist(models, at_most, -1.001 * limit).report.status, GF_INFEASIBLE);
  }
}

TEST(SoftPinch, HardFingersHoldNoMomentAboutTheirAxis) {
  for (const uint32_t model : {GF_FRICTION_MODEL_EXACT_CONE, GF_FRICTION_MODEL_OUTER_PYRAMID}) {
    const Solution s = twist({hard(), hard()}, pinch_options(model, 0.0, INFINITY), 1e-3);
    EXPECT_EQ(s.report.status, GF_INFEASIBLE) << gf_status_string(s.report.status);
    EXPECT_FALSE(s.forces);
  }
}

// --- Seeded random mixed grasps through every check of check_case --------------------------------

/**
 * Local forces strictly inside every model whatever the pyramid: a hard contact's tangential
 * force within 0.95 mu cos(pi/m) fn; a soft finger's (ft1, ft2, tau') within 0.95 mu fn / R, the
 * ball inside the inner soft pyramid (the outer polytope, whose faces touch the round cone,
 * shrunk by its circumradius R); a frictionless contact's fn alone. Returned with tau a moment.
 */
Vec interior_model_forces(std::mt19937_64& rng, const Vector& v) {
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const uint32_t m = v.options.pyramid_faces;
  std::vector<double> f;
  for (std::size_t i = 0; i < v.num_contacts; ++i) {
    const GfContactModel& model = v.models[i];
    const double fn = 0.5 + 1.5 * uniform(rng);
    const double mu = v.friction[i];
    f.push_back(fn);
    if (model.kind == GF_CONTACT_HARD) {
      const double r = uniform(rng) * 0.95 * std::cos(kPi / m) * mu * fn;
      const double phi = 2.0 * kPi * uniform(rng);
      f.push_back(r * std::cos(phi));
      f.push_back(r * std::sin(phi));
    } else if (model.kind == GF_CONTACT_SOFT) {
      const Eigen::Vector3d t = random_unit(rng) * uniform(rng) * 0.95 * mu * fn / soft_pyramid_circumradius(m);
      f.push_back(t[0]);
      f.push_back(t[1]);
      f.push_back(t[2] * model.torsion / mu);
    }
  }
  return Eigen::Map<const Vec>(f.data(), static_cast<Eigen::Index>(f.size()));
}

/** Even indices: a wrench held by interior forces (feasible); odd: a random wrench (unknown). */
std::pair<Vector, std::optional<bool>> random_mixed_problem(std::mt19937_64& rng, int index) {
  Vector v;
  v.name = "mixed_sweep_" + std::to_string(index);
  v.num_contacts = 2 + static_cast<std::size_t>(std::uniform_int_distribution<int>(0, 1)(rng));
  v.options.pyramid_faces = static_cast<uint32_t>(std::uniform_int_distribution<int>(3, 4)(rng));
  v.options.friction_model = static_cast<uint32_t>(std::uniform_int_distribution<int>(0, 2)(rng));
  for (std::size_t i = 0; i < v.num_contacts; ++i) {
    v.contacts.push_back(random_contact(rng));
    v.friction.push_back(v.contacts.back().friction);
    v.models.push_back(random_model(rng));
  }
  const Vec f = interior_model_forces(rng, v);
  if (index % 4 == 2) {  // normal-force limits bracketing the interior forces' normal components
    double lo = INFINITY, hi = 0.0;
    Eigen::Index at = 0;
    for (const GfContactModel& m : v.models) {
      lo = std::min(lo, f[at]);
      hi = std::max(hi, f[at]);
      at += static_cast<Eigen::Index>(components(m));
    }
    v.options.min_normal_force = 0.9 * lo;
    v.options.max_normal_force = 1.1 * hi;
  }
  Wrench w = -grasp_matrix(v.contacts, v.models) * f;
  std::optional<bool> feasible = true;
  if (index % 2 == 1) {
    std::normal_distribution<double> normal;
    for (Eigen::Index k = 0; k < 6; ++k) {
      w[k] = normal(rng);
    }
    feasible.reset();
  }
  Eigen::Map<Wrench>(v.wrench.data()) = w;
  return {v, feasible};
}

TEST(MixedSweep, SmallMixedGraspsAgreeWithEigenModelAndEnumeration) {
  std::mt19937_64 rng(20261217);
  const Worst before = worst();
  for (int index = 0; index < 400; ++index) {
    const auto [v, feasible] = random_mixed_problem(rng, index);
    check_case(v, feasible);
    if (::testing::Test::HasFailure()) {
      break;  // one problem's report is enough to debug
    }
  }
  // The sweep exercises what it is for: enumerated pyramids, cones, infeasible random wrenches.
  EXPECT_GE(worst().enumerated - before.enumerated, 100);
  EXPECT_GE(worst().cone_cases - before.cone_cases, 50);
  EXPECT_GE(worst().infeasible - before.infeasible, 20);
}

// --- Frictionless grasps: w is held iff -w is in the cone of the contact wrenches -----------------

TEST(Frictionless, HeldExactlyWhenMinusWIsInTheConeOfContactWrenches) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  int held = 0, not_held = 0, undecided = 0;
  for (int trial = 0; trial < 300; ++trial) {
    Vector v;
    v.name = "frictionless_" + std::to_string(trial);
    v.num_contacts = 3 + static_cast<std::size_t>(std::uniform_int_distribution<int>(0, 7)(rng));
    v.options.friction_model = static_cast<uint32_t>(std::uniform_int_distribution<int>(0, 2)(rng));
    for (std::size_t i = 0; i < v.num_contacts; ++i) {
      v.contacts.push_back(random_contact(rng));
      v.friction.push_back(v.contacts.back().friction);
      v.models.push_back(frictionless());
    }
    const Grasp wrenches = grasp_matrix(v.contacts, v.models);  // columns (n_i, p_i x n_i)
    // A combination with some negative weights: -w inside the cone or not, about half each.
    Vec x(static_cast<Eigen::Index>(v.num_contacts));
    for (Eigen::Index i = 0; i < x.size(); ++i) {
      x[i] = uniform(rng) - (trial % 2 == 0 ? 0.0 : 0.25);
    }
    const Wrench w = -wrenches * x;
    Eigen::Map<Wrench>(v.wrench.data()) = w;
    const Vec y = nnls(wrenches, -w);
    EXPECT_GE(y.minCoeff(), 0.0);
    const double residual = (wrenches * y + w).norm() / (w.norm() + wrenches.norm() * y.norm());
    std::optional<bool> verdict;
    if (residual <= 1e-10) {
      verdict = true;
      ++held;
    } else if (residual >= 1e-6) {
      verdict = false;
      ++not_held;
    } else {
      ++undecided;  // too close to the cone's boundary for either verdict to be certain
    }
    if (verdict) {
      check_case(v, verdict);
    }
    if (::testing::Test::HasFailure()) {
      ADD_FAILURE() << "trial " << trial << ", NNLS residual " << residual;
      break;
    }
  }
  EXPECT_GE(held, 100);
  EXPECT_GE(not_held, 50);
  EXPECT_LE(undecided, 10);
  std::printf("[ figures  ] frictionless: %d held, %d not held (NNLS), %d undecided\n", held, not_held, undecided);
}

TEST(Frictionless, NnlsSolvesKnownProblems) {
  // Inside the cone: exact nonnegative weights. Outside: the projection onto the cone.
  Matrix a(2, 3);
  a << 1.0, 0.0, 1.0, 0.0, 1.0, 1.0;
  const Vec inside = nnls(a, Eigen::Vector2d(2.0, 3.0));
  EXPECT_LE((a * inside - Eigen::Vector2d(2.0, 3.0)).norm(), 1e-12);
  EXPECT_GE(inside.minCoeff(), 0.0);
  const Vec outside = nnls(a, Eigen::Vector2d(-1.0, 2.0));
  EXPECT_LE((a * outside - Eigen::Vector2d(0.0, 2.0)).norm(), 1e-12) << outside.transpose();
  EXPECT_TRUE(nnls(a, Eigen::Vector2d(-1.0, -1.0)).isZero(0.0));
}

}  // namespace
}  // namespace gftest
