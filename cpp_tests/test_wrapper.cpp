// (d) of the test plan: the RAII wrapper graspforce.hpp, including its error policy.
#include "graspforce.hpp"
#include "report_grasp.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <string>
#include <type_traits>

namespace gftest {
namespace {

static_assert(!std::is_copy_constructible_v<graspforce::Solver>, "Solver owns its handle");
static_assert(!std::is_copy_assignable_v<graspforce::Solver>, "Solver owns its handle");
static_assert(std::is_nothrow_move_constructible_v<graspforce::Solver>, "movable into containers");
static_assert(std::is_nothrow_move_assignable_v<graspforce::Solver>, "movable into containers");

std::vector<GfContact> contacts() {
  const std::array<GfContact, 3> c = report_contacts();
  return {c.begin(), c.end()};
}

/** Throws graspforce::Error from `call` and returns it. */
template <typename Call>
graspforce::Error error_of(Call call) {
  try {
    call();
  } catch (const graspforce::Error& e) {
    return e;
  }
  ADD_FAILURE() << "no graspforce::Error thrown";
  return graspforce::Error(GF_OK, "");
}

TEST(Wrapper, SolvesAndReadsForcesIntoEigenWithoutCopies) {
  graspforce::Solver solver(contacts());
  EXPECT_EQ(solver.num_contacts(), 3u);
  EXPECT_EQ(solver.num_forces(), 9u);
  solver.set_wrench(kEx1Wrench);
  const GfReport report = solver.solve();
  ASSERT_EQ(report.status, GF_OK);
  EXPECT_NEAR(report.force_norm, kEx1Norm, 1e-9);

  Eigen::VectorXd f(static_cast<Eigen::Index>(solver.num_forces()));
  ASSERT_EQ(solver.forces(f.data(), static_cast<std::size_t>(f.size())), GF_OK);
  const std::vector<double> g = solver.grasp_matrix();
  ASSERT_EQ(g.size(), solver.grasp_matrix_size());
  const Eigen::Map<const Eigen::Matrix<double, 6, Eigen::Dynamic>> G(g.data(), 6, f.size());
  const Eigen::Map<const Eigen::Matrix<double, 6, 1>> w(kEx1Wrench.data());
  EXPECT_LE((G * f + w).norm(), 1e-12);
  const std::vector<double> copy = solver.forces();
  EXPECT_EQ(Eigen::Map<const Eigen::VectorXd>(copy.data(), f.size()), f);
}

TEST(Wrapper, UsageErrorsThrowWithStatusAndLibraryMessage) {
  std::vector<GfContact> bad = contacts();
  bad[2].friction = -1.0;
  const graspforce::Error create = error_of([&] { graspforce::Solver s(bad); });
  EXPECT_EQ(create.status(), GF_INVALID_ARGUMENT);
  EXPECT_NE(std::string(create.what()).find("contact 2"), std::string::npos) << create.what();

  graspforce::Solver solver(contacts());
  const double nan_wrench[6] = {std::nan(""), 0, 0, 0, 0, 0};
  EXPECT_EQ(error_of([&] { solver.set_wrench(nan_wrench); }).status(), GF_INVALID_ARGUMENT);
  EXPECT_EQ(error_of([&] { solver.set_contacts(bad); }).status(), GF_INVALID_ARGUMENT);
  solver.set_wrench(kEx1Wrench);
  ASSERT_EQ(solver.solve().status, GF_OK);
  double small[8];
  const graspforce::Error buffer = error_of([&] { solver.forces(small, 8); });
  EXPECT_EQ(buffer.status(), GF_BUFFER_TOO_SMALL);
  EXPECT_NE(std::string(buffer.what()).find("9 values needed"), std::string::npos) << buffer.what();
  EXPECT_EQ(error_of([&] { solver.grasp_matrix(small, 8); }).status(), GF_BUFFER_TOO_SMALL);
}

TEST(Wrapper, OutcomesAreReturnedNotThrown) {
  GfOptions options = gf_options_default();
  options.max_normal_force = 10.0;
  graspforce::Solver solver(contacts(), options);
  double f[9];
  EXPECT_EQ(solver.forces(f, 9), GF_NOT_SOLVED);
  solver.set_wrench(kPull);
  EXPECT_EQ(solver.solve().status, GF_INFEASIBLE);
  EXPECT_EQ(solver.forces(f, 9), GF_NOT_SOLVED);
  // Only the allocating convenience, which has no status to return, throws.
  EXPECT_EQ(error_of([&] { solver.forces(); }).status(), GF_NOT_SOLVED);

  GfOptions few = gf_options_default();
  few.method = GF_METHOD_DUAL_GRADIENT;
  few.max_iterations = 3;
  graspforce::Solver limited(contacts(), few);
  limited.set_wrench(kEx1Wrench);
  EXPECT_EQ(limited.solve().status, GF_MAX_ITERATIONS);
  EXPECT_EQ(limited.forces(f, 9), GF_MAX_ITERATIONS);
}

TEST(Wrapper, MovesTransferOwnershipAndMovedFromThrowsNullPointer) {
  graspforce::Solver a(contacts());
  graspforce::Solver b(std::move(a));
  b.set_wrench(kEx1Wrench);
  EXPECT_EQ(b.solve().status, GF_OK);
  EXPECT_EQ(a.num_contacts(), 0u);  // NOLINT(bugprone-use-after-move): the documented state
  EXPECT_EQ(a.handle(), nullptr);
  const graspforce::Error moved = error_of([&] { a.set_wrench(kEx1Wrench); });
  EXPECT_EQ(moved.status(), GF_NULL_POINTER);
  EXPECT_NE(std::string(moved.what()).find("solver"), std::string::npos) << moved.what();
  EXPECT_EQ(error_of([&] { a.solve(); }).status(), GF_NULL_POINTER);

  // Assignment releases the old handle (valgrind and ASan check that) and takes the new one.
  graspforce::Solver c(contacts());
  c = std::move(b);
  EXPECT_EQ(c.num_contacts(), 3u);
  double f[9];
  EXPECT_EQ(c.forces(f, 9), GF_OK) << "the solution moves with the handle";
  a = std::move(c);
  EXPECT_EQ(a.forces(f, 9), GF_OK) << "a moved-from Solver can be assigned to";
}

TEST(Wrapper, GraspMatrixFactoryWarmStartAndGeometryUpdates) {
  graspforce::Solver geometry(contacts());
  const std::vector<double> g = geometry.grasp_matrix();
  const double mu[3] = {0.3, 0.3, 0.3};
  graspforce::Solver matrix = graspforce::Solver::from_grasp_matrix(g.data(), 3, mu);
  EXPECT_EQ(matrix.grasp_matrix(), g);
  matrix.set_wrench(kEx1Wrench);
  const double warm = matrix.solve().force_norm;
  matrix.reset_warm_start();
  matrix.set_contacts(contacts());
  matrix.set_wrench(kEx1Wrench);
  EXPECT_NEAR(matrix.solve().force_norm, warm, 1e-12);
  EXPECT_EQ(error_of([&] { graspforce::Solver::from_grasp_matrix(g.data(), 0, mu); }).status(), GF_INVALID_ARGUMENT);
}

}  // namespace
}  // namespace gftest
