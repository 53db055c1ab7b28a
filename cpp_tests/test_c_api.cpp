// (d) of the test plan: the C API's contract (header docs, docs/design.md section 4) called directly.
#include "graspforce.h"
#include "report_grasp.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <string>
#include <tuple>
#include <vector>

namespace gftest {
namespace {

constexpr double kSentinel = -12345.0;

std::string message(const GfSolver* solver) { return gf_solver_last_error(solver); }

class CApi : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::array<GfContact, 3> c = report_contacts();
    ASSERT_EQ(gf_solver_create(c.data(), c.size(), nullptr, &solver_), GF_OK) << message(nullptr);
  }

  void TearDown() override { gf_solver_destroy(solver_); }

  /** A failed call must leave the handle able to solve Example 1 exactly. */
  void expect_still_solves() {
    ASSERT_EQ(gf_solver_set_wrench(solver_, kEx1Wrench.data()), GF_OK) << message(solver_);
    GfReport report{};
    ASSERT_EQ(gf_solver_solve(solver_, &report), GF_OK) << message(solver_);
    EXPECT_NEAR(report.force_norm, kEx1Norm, 1e-9);
    std::array<double, 9> f{};
    EXPECT_EQ(gf_solver_forces(solver_, f.data(), f.size()), GF_OK);
  }

  void solve_ex1() {
    ASSERT_EQ(gf_solver_set_wrench(solver_, kEx1Wrench.data()), GF_OK);
    ASSERT_EQ(gf_solver_solve(solver_, nullptr), GF_OK);
  }

  GfSolver* solver_ = nullptr;
};

struct NamedCall {
  const char* argument;  // what the library's message must name
  std::function<GfStatus()> call;
};

TEST_F(CApi, NullHandleGivesNullPointerEverywhere) {
  std::array<double, 54> buf{};
  GfReport report{};
  GfEvaluation evaluation{};
  std::size_t n = 0;
  const std::array<GfContact, 3> c = report_contacts();
  const double mu[3] = {0.3, 0.3, 0.3};
  const std::vector<std::function<GfStatus()>> calls = {
      [&] { return gf_solver_set_contacts(nullptr, c.data(), 3); },
      [&] { return gf_solver_set_grasp_matrix(nullptr, buf.data(), 3, mu); },
      [&] { return gf_solver_set_normal_force_limits(nullptr, mu, mu, 3); },
      [&] { return gf_solver_set_wrench(nullptr, kEx1Wrench.data()); },
      [&] { return gf_solver_solve(nullptr, &report); },
      [&] { return gf_solver_report(nullptr, &report); },
      [&] { return gf_solver_reset_warm_start(nullptr); },
      [&] { return gf_solver_forces(nullptr, buf.data(), buf.size()); },
      [&] { return gf_solver_object_forces(nullptr, buf.data(), buf.size()); },
      [&] { return gf_solver_grasp_matrix(nullptr, buf.data(), buf.size()); },
      [&] { return gf_solver_evaluate(nullptr, buf.data(), 9, &evaluation); },
      [&] { return gf_solver_num_contacts(nullptr, &n); },
  };
  for (std::size_t k = 0; k < calls.size(); ++k) {
    EXPECT_EQ(calls[k](), GF_NULL_POINTER) << "call " << k;
    EXPECT_NE(message(nullptr).find("solver"), std::string::npos) << message(nullptr);
    expect_still_solves();
  }
  gf_solver_destroy(nullptr);  // documented no-op
}

TEST_F(CApi, NullArgumentsGiveNullPointerAndNameTheArgument) {
  solve_ex1();
  std::array<double, 54> buf{};
  const double mu[3] = {0.3, 0.3, 0.3};
  const std::vector<NamedCall> calls = {
      {"contacts", [&] { return gf_solver_set_contacts(solver_, nullptr, 3); }},
      {"grasp_matrix", [&] { return gf_solver_set_grasp_matrix(solver_, nullptr, 3, mu); }},
      {"friction", [&] { return gf_solver_set_grasp_matrix(solver_, buf.data(), 3, nullptr); }},
      {"min", [&] { return gf_solver_set_normal_force_limits(solver_, nullptr, mu, 3); }},
      {"max", [&] { return gf_solver_set_normal_force_limits(solver_, mu, nullptr, 3); }},
      {"wrench", [&] { return gf_solver_set_wrench(solver_, nullptr); }},
      {"out_report", [&] { return gf_solver_report(solver_, nullptr); }},
      {"out_forces", [&] { return gf_solver_forces(solver_, nullptr, 9); }},
      {"out_forces", [&] { return gf_solver_object_forces(solver_, nullptr, 9); }},
      {"out", [&] { return gf_solver_grasp_matrix(solver_, nullptr, 54); }},
      {"forces", [&] {
         GfEvaluation e{};
         return gf_solver_evaluate(solver_, nullptr, 9, &e);
       }},
      {"out_evaluation", [&] { return gf_solver_evaluate(solver_, buf.data(), 9, nullptr); }},
      {"out_num_contacts", [&] { return gf_solver_num_contacts(solver_, nullptr); }},
  };
  for (const NamedCall& c : calls) {
    EXPECT_EQ(c.call(), GF_NULL_POINTER) << c.argument;
    EXPECT_NE(message(solver_).find(c.argument), std::string::npos) << message(solver_);
    expect_still_solves();
  }
  // The report is optional for solve.
  EXPECT_EQ(gf_solver_solve(solver_, nullptr), GF_OK);
}

TEST(CApiCreate, NullPointersLeaveTheOutputUntouched) {
  const std::array<GfContact, 3> c = report_contacts();
  const std::vector<double> g(54, 0.0);
  const double mu[3] = {0.3, 0.3, 0.3};
  GfSolver* out = nullptr;
  EXPECT_EQ(gf_solver_create(nullptr, 3, nullptr, &out), GF_NULL_POINTER);
  EXPECT_NE(message(nullptr).find("contacts"), std::string::npos);
  EXPECT_EQ(gf_solver_create(c.data(), 3, nullptr, nullptr), GF_NULL_POINTER);
  EXPECT_EQ(gf_solver_create_from_grasp_matrix(nullptr, 3, mu, nullptr, &out), GF_NULL_POINTER);
  EXPECT_EQ(gf_solver_create_from_grasp_matrix(g.data(), 3, nullptr, nullptr, &out), GF_NULL_POINTER);
  EXPECT_EQ(gf_solver_create_from_grasp_matrix(g.data(), 3, mu, nullptr, nullptr), GF_NULL_POINTER);
  EXPECT_EQ(out, nullptr);
}

TEST_F(CApi, ForcesBeforeSolveOrAfterAChangeAreNotSolved) {
  std::array<double, 9> f;
  f.fill(kSentinel);
  EXPECT_EQ(gf_solver_forces(solver_, f.data(), f.size()), GF_NOT_SOLVED);
  EXPECT_EQ(gf_solver_object_forces(solver_, f.data(), f.size()), GF_NOT_SOLVED);
  GfReport report{};
  ASSERT_EQ(gf_solver_report(solver_, &report), GF_OK);
  EXPECT_EQ(report.status, GF_NOT_SOLVED);
  solve_ex1();
  ASSERT_EQ(gf_solver_set_wrench(solver_, kEx1Wrench.data()), GF_OK);
  EXPECT_EQ(gf_solver_forces(solver_, f.data(), f.size()), GF_NOT_SOLVED) << "the wrench changed";
  solve_ex1();
  const std::array<GfContact, 3> c = report_contacts();
  ASSERT_EQ(gf_solver_set_contacts(solver_, c.data(), c.size()), GF_OK);
  EXPECT_EQ(gf_solver_forces(solver_, f.data(), f.size()), GF_NOT_SOLVED) << "the contacts changed";
  for (double x : f) {
    EXPECT_EQ(x, kSentinel) << "nothing may be written";
  }
  EXPECT_FALSE(message(solver_).empty());
  expect_still_solves();
}

TEST_F(CApi, SmallBuffersAreRefusedAndLeftUntouched) {
  solve_ex1();
  std::array<double, 60> buf;
  buf.fill(kSentinel);
  EXPECT_EQ(gf_solver_forces(solver_, buf.data(), 8), GF_BUFFER_TOO_SMALL);
  EXPECT_EQ(gf_solver_object_forces(solver_, buf.data(), 8), GF_BUFFER_TOO_SMALL);
  EXPECT_EQ(gf_solver_grasp_matrix(solver_, buf.data(), 53), GF_BUFFER_TOO_SMALL);
  EXPECT_EQ(gf_solver_forces(solver_, buf.data(), 0), GF_BUFFER_TOO_SMALL);
  for (double x : buf) {
    ASSERT_EQ(x, kSentinel);
  }
  EXPECT_NE(message(solver_).find("9"), std::string::npos) << message(solver_);
  // A larger buffer is fine: exactly the result is written.
  EXPECT_EQ(gf_solver_forces(solver_, buf.data(), buf.size()), GF_OK);
  EXPECT_NE(buf[8], kSentinel);
  EXPECT_EQ(buf[9], kSentinel);
  expect_still_solves();
}

GfStatus create_with(const GfOptions& options) {
  const std::array<GfContact, 3> c = report_contacts();
  GfSolver* s = nullptr;
  const GfStatus status = gf_solver_create(c.data(), c.size(), &options, &s);
  gf_solver_destroy(s);
  return status;
}

TEST(CApiOptions, OutOfRangeIntegersAndValuesAreInvalidArguments) {
  const std::vector<std::function<void(GfOptions&)>> bad = {
      [](GfOptions& o) { o.friction_model = GF_FRICTION_MODEL_EXACT_CONE, o.method = GF_METHOD_DUAL_GRADIENT; },
      [](GfOptions& o) { o.friction_model = 3; },
      [](GfOptions& o) { o.friction_model = std::numeric_limits<uint32_t>::max(); },
      [](GfOptions& o) { o.method = 4; },
      [](GfOptions& o) { o.friction_model = GF_FRICTION_MODEL_EXACT_CONE, o.method = GF_METHOD_ADAPTIVE_GRADIENT; },
      [](GfOptions& o) { o.method = std::numeric_limits<uint32_t>::max(); },
      [](GfOptions& o) { o.pyramid_faces = 2; },
      [](GfOptions& o) { o.pyramid_faces = GF_MAX_PYRAMID_FACES + 1; },
      [](GfOptions& o) { o.tolerance = 0.0; },
      [](GfOptions& o) { o.max_iterations = 0; },
      [](GfOptions& o) { o.step_size = std::nan(""); },
      [](GfOptions& o) { o.min_normal_force = 2.0, o.max_normal_force = 1.0; },
      [](GfOptions& o) { o.min_normal_force = -1.0; },
  };
  for (std::size_t k = 0; k < bad.size(); ++k) {
    GfOptions options = gf_options_default();
    bad[k](options);
    EXPECT_EQ(create_with(options), GF_INVALID_ARGUMENT) << "case " << k;
    EXPECT_FALSE(message(nullptr).empty());
  }
  EXPECT_EQ(create_with(gf_options_default()), GF_OK);
}

TEST(CApiOptions, DefaultsAreTheDocumentedOnes) {
  const GfOptions o = gf_options_default();
  EXPECT_EQ(o.friction_model, GF_FRICTION_MODEL_OUTER_PYRAMID);
  EXPECT_EQ(o.pyramid_faces, 12u);
  EXPECT_EQ(o.method, GF_METHOD_EXACT);
  EXPECT_EQ(o.step_size, 0.0);
  EXPECT_EQ(o.tolerance, 1e-4);
  EXPECT_EQ(o.max_iterations, 100000u);
  EXPECT_EQ(o.min_normal_force, 0.0);
  EXPECT_TRUE(std::isinf(o.max_normal_force));
}

TEST_F(CApi, BadGeometryAndWrenchAreRefusedWithoutChangingTheSolver) {
  const std::vector<std::function<void(GfContact&)>> bad = {
      [](GfContact& c) { c.normal[0] = c.normal[1] = c.normal[2] = 0.0; },
      [](GfContact& c) { std::memcpy(c.tangent, c.normal, sizeof c.tangent); },
      [](GfContact& c) { c.friction = 0.0; },
      [](GfContact& c) { c.position[1] = std::nan(""); },
      [](GfContact& c) { c.position[0] = 1e101; },
  };
  for (std::size_t k = 0; k < bad.size(); ++k) {
    std::array<GfContact, 3> c = report_contacts();
    bad[k](c[1]);
    GfSolver* other = nullptr;
    EXPECT_EQ(gf_solver_create(c.data(), 3, nullptr, &other), GF_INVALID_ARGUMENT) << "case " << k;
    EXPECT_NE(message(nullptr).find("contact 1"), std::string::npos) << message(nullptr);
    EXPECT_EQ(gf_solver_set_contacts(solver_, c.data(), 3), GF_INVALID_ARGUMENT) << "case " << k;
    expect_still_solves();
  }
  const std::array<GfContact, 3> c = report_contacts();
  GfSolver* other = nullptr;
  EXPECT_EQ(gf_solver_create(c.data(), 0, nullptr, &other), GF_INVALID_ARGUMENT);
  EXPECT_EQ(gf_solver_create(c.data(), GF_MAX_CONTACTS + 1, nullptr, &other), GF_INVALID_ARGUMENT);
  EXPECT_EQ(gf_solver_set_contacts(solver_, c.data(), 2), GF_INVALID_ARGUMENT);
  const double nan_wrench[6] = {0.0, 0.0, std::nan(""), 0.0, 0.0, 0.0};
  solve_ex1();
  EXPECT_EQ(gf_solver_set_wrench(solver_, nan_wrench), GF_INVALID_ARGUMENT);
  std::array<double, 9> f{};
  EXPECT_EQ(gf_solver_forces(solver_, f.data(), f.size()), GF_OK) << "a refused wrench changes nothing";
  expect_still_solves();
}

TEST(CApiStatus, StringsForEveryIntegerAndTheVersion) {
  for (uint32_t unknown : {10u, 1000u, std::numeric_limits<uint32_t>::max()}) {
    EXPECT_STREQ(gf_status_string(unknown), "unknown status");
  }
  std::vector<std::string> known;
  for (uint32_t s = GF_OK; s <= GF_NUMERICAL_ERROR; ++s) {
    known.emplace_back(gf_status_string(s));
    EXPECT_NE(known.back(), "unknown status");
    EXPECT_FALSE(known.back().empty());
  }
  std::sort(known.begin(), known.end());
  EXPECT_EQ(std::unique(known.begin(), known.end()), known.end()) << "names are distinct";
  EXPECT_STREQ(gf_version(), GF_VERSION);
}

// The numeric version is the header's, by the documented formula, and usable in #if.
TEST(CApiVersion, NumberIsTheHeadersByTheDocumentedFormula) {
#if GF_VERSION_NUMBER != GF_VERSION_MAJOR * 10000 + GF_VERSION_MINOR * 100 + GF_VERSION_PATCH
#error "GF_VERSION_NUMBER is not major * 10000 + minor * 100 + patch"
#endif
  EXPECT_EQ(gf_version_number(), static_cast<uint32_t>(GF_VERSION_NUMBER));
  const std::string dotted = std::to_string(GF_VERSION_MAJOR) + "." + std::to_string(GF_VERSION_MINOR) + "." +
                             std::to_string(GF_VERSION_PATCH);
  EXPECT_EQ(dotted, GF_VERSION);
}

TEST(CApiSolve, InfeasibleSolveReportsAndHoldsNothing) {
  const std::array<GfContact, 3> c = report_contacts();
  GfOptions options = gf_options_default();
  options.max_normal_force = 10.0;
  GfSolver* s = nullptr;
  ASSERT_EQ(gf_solver_create(c.data(), 3, &options, &s), GF_OK);
  ASSERT_EQ(gf_solver_set_wrench(s, kPull.data()), GF_OK);
  GfReport report{};
  EXPECT_EQ(gf_solver_solve(s, &report), GF_INFEASIBLE);
  EXPECT_EQ(report.status, GF_INFEASIBLE);
  EXPECT_NE(message(s).find("infeasible"), std::string::npos) << message(s);
  std::array<double, 9> f{};
  EXPECT_EQ(gf_solver_forces(s, f.data(), f.size()), GF_NOT_SOLVED);
  ASSERT_EQ(gf_solver_set_wrench(s, kEx1Wrench.data()), GF_OK);
  EXPECT_EQ(gf_solver_solve(s, &report), GF_OK) << "the handle recovers";
  EXPECT_NEAR(report.force_norm, kEx1Norm, 1e-9);
  gf_solver_destroy(s);
}

/** A dual-gradient solver of Example 2 with the given limit and step. */
GfSolver* dual_gradient(uint32_t max_iterations, double step_size) {
  const std::array<GfContact, 3> c = report_contacts();
  GfOptions options = gf_options_default();
  options.method = GF_METHOD_DUAL_GRADIENT;
  options.max_iterations = max_iterations;
  options.step_size = step_size;
  GfSolver* s = nullptr;
  EXPECT_EQ(gf_solver_create(c.data(), 3, &options, &s), GF_OK);
  EXPECT_EQ(gf_solver_set_wrench(s, kEx2Wrench.data()), GF_OK);
  return s;
}

TEST(CApiSolve, IterationLimitAndDivergenceHandOutTheLastIterateWithTheirStatus) {
  for (const auto& [limit, step, want] : {std::make_tuple(5u, 0.7, GF_MAX_ITERATIONS),
                                          std::make_tuple(100000u, 5.0, GF_DIVERGED)}) {
    GfSolver* s = dual_gradient(limit, step);
    GfReport report{};
    EXPECT_EQ(gf_solver_solve(s, &report), want);
    EXPECT_EQ(report.status, want);
    std::array<double, 9> f;
    f.fill(kSentinel);
    EXPECT_EQ(gf_solver_forces(s, f.data(), f.size()), want) << "same status again, never GF_OK";
    EXPECT_NE(f[0], kSentinel) << "the last iterate is written";
    gf_solver_destroy(s);
  }
}

TEST_F(CApi, ReportEvaluateAndContactCountAgree) {
  GfReport solved{};
  ASSERT_EQ(gf_solver_set_wrench(solver_, kEx1Wrench.data()), GF_OK);
  ASSERT_EQ(gf_solver_solve(solver_, &solved), GF_OK);
  GfReport again{};
  ASSERT_EQ(gf_solver_report(solver_, &again), GF_OK);
  EXPECT_EQ(std::memcmp(&solved, &again, sizeof solved), 0);
  std::array<double, 9> f{};
  ASSERT_EQ(gf_solver_forces(solver_, f.data(), f.size()), GF_OK);
  GfEvaluation e{};
  ASSERT_EQ(gf_solver_evaluate(solver_, f.data(), f.size(), &e), GF_OK);
  EXPECT_DOUBLE_EQ(e.force_norm, solved.force_norm);
  EXPECT_DOUBLE_EQ(e.equilibrium_residual, solved.equilibrium_residual);
  EXPECT_EQ(gf_solver_evaluate(solver_, f.data(), 8, &e), GF_INVALID_ARGUMENT);
  std::size_t n = 0;
  ASSERT_EQ(gf_solver_num_contacts(solver_, &n), GF_OK);
  EXPECT_EQ(n, 3u);
  // Object-frame forces of Example 1 sum to the weight's opposite: (0, 0, 1).
  std::array<double, 9> object{};
  ASSERT_EQ(gf_solver_object_forces(solver_, object.data(), object.size()), GF_OK);
  EXPECT_NEAR(object[2] + object[5] + object[8], 1.0, 1e-12);
}

TEST_F(CApi, WarmStartResetGivesTheSameOptimum) {
  solve_ex1();
  std::array<double, 9> warm{};
  ASSERT_EQ(gf_solver_forces(solver_, warm.data(), warm.size()), GF_OK);
  ASSERT_EQ(gf_solver_reset_warm_start(solver_), GF_OK);
  solve_ex1();
  std::array<double, 9> cold{};
  ASSERT_EQ(gf_solver_forces(solver_, cold.data(), cold.size()), GF_OK);
  for (std::size_t k = 0; k < warm.size(); ++k) {
    EXPECT_NEAR(warm[k], cold[k], 1e-12);
  }
}

}  // namespace
}  // namespace gftest
