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

// Batch solving through the wrapper: a sequence equals single solves with the reset rule, a
// batch equals one Solver per grasp, bit for bit; usage errors throw, outcomes do not.
static_assert(!std::is_copy_constructible_v<graspforce::Batch>, "Batch owns its handle");
static_assert(std::is_nothrow_move_constructible_v<graspforce::Batch>, "movable into containers");

TEST(Wrapper, SolveSequenceEqualsSingleSolves) {
  graspforce::Solver seq(contacts());
  graspforce::Solver one(contacts());
  const std::array<double, 18> wrenches = {0, 0, -1, 0, 0, 0, 1, -2, 5, -4, 1, 2, 0, 0, 0, 0, 0, 0};
  std::vector<double> forces(27);
  std::vector<GfReport> reports(3);
  seq.solve_sequence(wrenches.data(), 3, forces.data(), forces.size(), reports.data(), reports.size());
  for (std::size_t k = 0; k < 3; ++k) {
    one.set_wrench(wrenches.data() + 6 * k);
    const GfReport r = one.solve();
    ASSERT_EQ(r.status, GF_OK);
    EXPECT_EQ(r.force_norm, reports[k].force_norm) << k;
    EXPECT_EQ(r.iterations, reports[k].iterations) << k;
    EXPECT_EQ(one.forces(), std::vector<double>(forces.begin() + 9 * k, forces.begin() + 9 * (k + 1))) << k;
  }
  EXPECT_EQ(error_of([&] { seq.solve_sequence(wrenches.data(), 3, forces.data(), 26, reports.data(), 3); }).status(),
            GF_BUFFER_TOO_SMALL);
}

TEST(Wrapper, BatchEqualsOneSolverPerGrasp) {
  std::vector<GfContact> all = contacts();
  const std::vector<GfContact> more = contacts();
  all.insert(all.end(), more.begin(), more.end());
  all.push_back(more[0]);
  all.back().normal[0] = all.back().normal[1] = all.back().normal[2] = 0.0;  // refused
  const std::vector<std::size_t> offsets = {0, 3, 6, 7};
  const std::vector<std::array<double, 6>> wrenches = {kEx1Wrench, kEx2Wrench, kEx1Wrench};
  graspforce::Batch batch(2);
  EXPECT_EQ(batch.num_threads(), 2u);
  const graspforce::BatchResult r = batch.solve(all, offsets, wrenches);
  ASSERT_EQ(r.statuses, (std::vector<std::uint32_t>{GF_OK, GF_OK, GF_INVALID_ARGUMENT}));
  EXPECT_NE(batch.last_error().find("grasp 2: invalid argument"), std::string::npos) << batch.last_error();
  for (std::size_t g = 0; g < 2; ++g) {
    graspforce::Solver solver(contacts());
    solver.set_wrench(wrenches[g]);
    EXPECT_EQ(solver.solve().force_norm, r.reports[g].force_norm) << g;
    EXPECT_EQ(solver.forces(), std::vector<double>(r.forces.begin() + 9 * g, r.forces.begin() + 9 * (g + 1))) << g;
  }
  EXPECT_TRUE(batch.solve({}, {0}, {}).statuses.empty());
  EXPECT_EQ(error_of([&] { batch.solve(all, {0, 3, 6, 6}, wrenches); }).status(), GF_INVALID_ARGUMENT);
  EXPECT_EQ(error_of([&] { batch.solve(all, {0, 3}, wrenches); }).status(), GF_INVALID_ARGUMENT);
  graspforce::Batch moved = std::move(batch);
  EXPECT_EQ(moved.num_threads(), 2u);
  EXPECT_EQ(error_of([&] { batch.num_threads(); }).status(), GF_NULL_POINTER);
  EXPECT_EQ(error_of([&] { graspforce::Batch(GF_MAX_THREADS + 1); }).status(), GF_INVALID_ARGUMENT);
}

// A batch of mixed contact models through the wrapper: force offsets the sums of the
// components, each grasp equal to a Solver::with_models of its own, bit for bit.
TEST(Wrapper, BatchWithModelsEqualsOneSolverPerGrasp) {
  std::vector<GfContact> all = contacts();
  const std::vector<GfContact> more = contacts();
  all.insert(all.end(), more.begin(), more.end());
  const GfContactModel hard{GF_CONTACT_HARD, 0.0}, soft{GF_CONTACT_SOFT, 0.1}, palm{GF_CONTACT_FRICTIONLESS, 0.0};
  const std::vector<GfContactModel> models = {soft, soft, hard, soft, hard, palm};
  const std::vector<std::size_t> offsets = {0, 3, 6};
  const std::vector<std::array<double, 6>> wrenches = {kEx1Wrench, kEx2Wrench};
  GfOptions cone = gf_options_default();
  cone.friction_model = GF_FRICTION_MODEL_EXACT_CONE;
  graspforce::Batch batch(2, cone);
  const graspforce::BatchResult r = batch.solve_with_models(all, models, offsets, wrenches);
  ASSERT_EQ(r.force_offsets, (std::vector<std::size_t>{0, 11, 19}));
  ASSERT_EQ(r.forces.size(), 19u);
  for (std::size_t g = 0; g < 2; ++g) {
    const std::vector<GfContact> grasp(all.begin() + 3 * g, all.begin() + 3 * g + 3);
    const std::vector<GfContactModel> grasp_models(models.begin() + 3 * g, models.begin() + 3 * g + 3);
    graspforce::Solver solver = graspforce::Solver::with_models(grasp, grasp_models, cone);
    solver.set_wrench(wrenches[g]);
    const GfReport one = solver.solve();
    EXPECT_EQ(one.status, r.statuses[g]) << g;
    EXPECT_EQ(one.force_norm, r.reports[g].force_norm) << g;
    if (one.status == GF_OK) {
      EXPECT_EQ(solver.forces(), std::vector<double>(r.forces.begin() + r.force_offsets[g],
                                                     r.forces.begin() + r.force_offsets[g + 1]))
          << g;
    }
  }
  EXPECT_EQ(error_of([&] { batch.solve_with_models(all, {soft}, offsets, wrenches); }).status(), GF_INVALID_ARGUMENT);
  std::vector<GfContactModel> unknown = models;
  unknown[4].kind = 7;
  const graspforce::Error e = error_of([&] { batch.solve_with_models(all, unknown, offsets, wrenches); });
  EXPECT_EQ(e.status(), GF_INVALID_ARGUMENT);
  EXPECT_NE(std::string(e.what()).find("contact 4: contact model kind 7"), std::string::npos) << e.what();
}

}  // namespace
}  // namespace gftest
