// Grasp analysis through the C API and the C++ wrapper (docs/design.md section 7): closed forms
// of force closure, min_friction and max_wrench.
#include "graspforce.hpp"
#include "report_grasp.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

namespace gftest {
namespace {

const double kPi = std::acos(-1.0);

GfOptions model(uint32_t friction_model, uint32_t faces) {
  GfOptions o = gf_options_default();
  o.friction_model = friction_model;
  o.pyramid_faces = faces;
  return o;
}

/** Three contacts at 120 degrees on the unit circle, normals at the centre turned by a. */
std::vector<GfContact> tilted(double a, double mu) {
  std::vector<GfContact> c;
  for (int i = 0; i < 3; ++i) {
    const double phi = 2.0 * kPi * i / 3.0;
    const double nx = -std::cos(phi + a), ny = -std::sin(phi + a);
    c.push_back({{std::cos(phi), std::sin(phi), 0.0}, {nx, ny, 0.0}, {-ny, nx, 0.0}, mu});
  }
  return c;
}

TEST(Analysis, ReportGraspIsForceClosureNeedingNoFriction) {
  const std::array<GfContact, 3> c = report_contacts();
  graspforce::Solver s(c.data(), c.size());
  std::array<double, 6> w{};
  EXPECT_TRUE(s.force_closure(&w));
  EXPECT_EQ(s.min_friction(), 0.0);
  double scale = 0.0;
  EXPECT_EQ(s.max_wrench(kEx2Wrench, &scale), GF_OK);
  EXPECT_EQ(scale, INFINITY);
}

TEST(Analysis, TwoFingersAreOpenAlongTheirAxisMoment) {
  const std::vector<GfContact> c = {{{1, 0, 0}, {-1, 0, 0}, {0, 0, 0}, 1.0}, {{-1, 0, 0}, {1, 0, 0}, {0, 0, 0}, 1.0}};
  graspforce::Solver s(c);
  std::array<double, 6> w{};
  EXPECT_FALSE(s.force_closure(&w));
  EXPECT_NEAR(std::fabs(w[3]), 1.0, 1e-12);
  EXPECT_EQ(s.min_friction(), INFINITY);
  // Through the C API: a NULL certificate buffer needs no length.
  uint32_t closed = 7;
  EXPECT_EQ(gf_solver_force_closure(s.handle(), &closed, nullptr, 0), GF_OK);
  EXPECT_EQ(closed, 0u);
  EXPECT_EQ(gf_solver_force_closure(s.handle(), &closed, w.data(), 5), GF_BUFFER_TOO_SMALL);
}

TEST(Analysis, TiltedNormalsNeedTanAOverMu) {
  for (double a : {0.2, 0.6}) {
    for (uint32_t m : {GF_FRICTION_MODEL_OUTER_PYRAMID, GF_FRICTION_MODEL_EXACT_CONE}) {
      graspforce::Solver s(tilted(a, 0.5), model(m, 4));
      const double expected = std::tan(a) / 0.5;
      EXPECT_NEAR(s.min_friction(), expected, 1e-9 * expected) << "model " << m << " a " << a;
      EXPECT_EQ(s.force_closure(), expected < 1.0);
    }
  }
}

TEST(Analysis, LiftingLimitOfTheTiltedGrasp) {
  // Equal ft2 = -s/3, fn = fmax, ft1 = -tan(a) fmax: 3 fmax mu (4 faces), 3 fmax sqrt(mu^2 - tan^2 a) (cone).
  const double a = 0.3, mu = 0.8, fmax = 2.5;
  const std::array<double, 3> lo = {0, 0, 0}, hi = {fmax, fmax, fmax};
  const std::array<double, 6> up = {0, 0, 1, 0, 0, 0};
  for (uint32_t m : {GF_FRICTION_MODEL_OUTER_PYRAMID, GF_FRICTION_MODEL_EXACT_CONE}) {
    graspforce::Solver s(tilted(a, mu), model(m, 4));
    ASSERT_EQ(gf_solver_set_normal_force_limits(s.handle(), lo.data(), hi.data(), 3), GF_OK);
    const double expected = m == GF_FRICTION_MODEL_EXACT_CONE
                                ? 3 * fmax * std::sqrt(mu * mu - std::tan(a) * std::tan(a))
                                : 3 * fmax * mu;
    double scale = 0.0;
    EXPECT_EQ(s.max_wrench(up, &scale), GF_OK);
    EXPECT_NEAR(scale, expected, 1e-10 * expected);
  }
}

TEST(Analysis, InfeasibleLimitsAndBadDirections) {
  const std::vector<GfContact> c = {{{1, 0, 0}, {-1, 0, 0}, {0, 0, 0}, 1.0}, {{-1, 0, 0}, {1, 0, 0}, {0, 0, 0}, 1.0}};
  graspforce::Solver s(c);
  const std::array<double, 2> lo = {1.0, 0.0}, hi = {2.0, 0.5};
  ASSERT_EQ(gf_solver_set_normal_force_limits(s.handle(), lo.data(), hi.data(), 2), GF_OK);
  double scale = 5.0;
  EXPECT_EQ(s.max_wrench({0, 0, 0, 1, 0, 0}, &scale), GF_INFEASIBLE);
  EXPECT_EQ(scale, 5.0);
  EXPECT_THROW(s.max_wrench({0, 0, 0, 0, 0, 0}, &scale), graspforce::Error);
  EXPECT_THROW(s.max_wrench({NAN, 0, 0, 0, 0, 1}, &scale), graspforce::Error);
  EXPECT_EQ(gf_solver_max_wrench(s.handle(), nullptr, &scale), GF_NULL_POINTER);
}

TEST(Analysis, EpsilonThroughTheWrapper) {
  const std::array<GfContact, 3> c = report_contacts();
  graspforce::Solver s(c.data(), c.size());
  const std::array<double, 2> l1 = s.epsilon_quality(GF_QUALITY_L1, 1.0);
  const std::array<double, 2> linf = s.epsilon_quality(GF_QUALITY_LINF, 1.0);
  EXPECT_GT(l1[0], 0.0);
  EXPECT_LE(l1[1] - l1[0], 1e-12 * l1[1]);
  // The L1 space lies inside the L-infinity one.
  EXPECT_LE(l1[1], linf[1] * (1 + 1e-12));
  EXPECT_THROW(s.epsilon_quality(2, 1.0), graspforce::Error);
  EXPECT_THROW(s.epsilon_quality(GF_QUALITY_L1, 0.0), graspforce::Error);
}

}  // namespace
}  // namespace gftest
