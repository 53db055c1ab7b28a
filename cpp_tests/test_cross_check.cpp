// (a)-(c) of the test plan: the library against the Eigen model, on the shared vectors and on a
// seeded sweep of small random problems.
#include "harness.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>

namespace gftest {

void PrintTo(const Vector& v, std::ostream* os) { *os << v.name; }

namespace {

constexpr double kPi = 3.14159265358979323846;

class SharedVector : public ::testing::TestWithParam<Vector> {};

TEST_P(SharedVector, AgreesWithEigenModelAndEnumeration) { check_case(GetParam(), GetParam().feasible); }

INSTANTIATE_TEST_SUITE_P(Vectors, SharedVector, ::testing::ValuesIn(shared_vectors()),
                         [](const ::testing::TestParamInfo<Vector>& info) { return info.param.name; });

// Exactly what the file holds (the counts of tests/vectors.rs and python/tests/test_vectors.py): a
// file that parses to fewer cases fails here, and every case loaded is one SharedVector test above.
TEST(SharedVectors, CoverTheTestPlan) {
  const VectorCounts n = count_vectors(shared_vectors());
  const VectorCounts& want = kSharedVectorCounts;
  EXPECT_EQ(n.grasps, want.grasps);
  EXPECT_EQ(n.cases, want.cases);
  EXPECT_EQ(n.infeasible, want.infeasible);
  EXPECT_EQ(n.with_norm, want.with_norm);
  EXPECT_EQ(n.with_forces, want.with_forces);
  EXPECT_EQ(n.matrix_grasps, want.matrix_grasps);
  EXPECT_EQ(n.matrix_cases, want.matrix_cases);
  EXPECT_EQ(n.limited_grasps, want.limited_grasps);
  EXPECT_EQ(n.per_contact_limited_grasps, want.per_contact_limited_grasps);
  EXPECT_EQ(n.cone_cases, want.cone_cases);
  EXPECT_EQ(n.soft_grasps, want.soft_grasps);
  EXPECT_EQ(n.frictionless_grasps, want.frictionless_grasps);
}

Eigen::Vector3d random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  return Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
}

/** A contact on the unit sphere, normal roughly inward and not unit, tangent random or zero. */
GfContact random_contact(std::mt19937_64& rng, bool automatic_tangent) {
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const Eigen::Vector3d p = random_unit(rng);
  const Eigen::Vector3d n = (0.3 * random_unit(rng) - p).normalized() * (0.5 + 1.5 * uniform(rng));
  const Eigen::Vector3d t = automatic_tangent ? Eigen::Vector3d::Zero() : random_unit(rng);
  GfContact c{};
  for (int k = 0; k < 3; ++k) {
    c.position[k] = p[k];
    c.normal[k] = n[k];
    c.tangent[k] = t[k];
  }
  c.friction = 0.2 + 0.8 * uniform(rng);
  return c;
}

/** Local forces strictly inside the inscribed circle of both pyramids. */
Vec interior_forces(std::mt19937_64& rng, const Vector& v) {
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double shrink = 0.95 * std::cos(kPi / v.options.pyramid_faces);
  Vec f(3 * static_cast<Eigen::Index>(v.num_contacts));
  for (std::size_t i = 0; i < v.num_contacts; ++i) {
    const double fn = 0.5 + 1.5 * uniform(rng);
    const double r = uniform(rng) * shrink * v.friction[i] * fn;
    const double phi = 2.0 * kPi * uniform(rng);
    f.segment<3>(3 * static_cast<Eigen::Index>(i)) << fn, r * std::cos(phi), r * std::sin(phi);
  }
  return f;
}

void bracket_normal_forces(std::mt19937_64& rng, const Vec& f, GfOptions& options) {
  double lo = f[0];
  double hi = f[0];
  for (Eigen::Index i = 3; i < f.size(); i += 3) {
    lo = std::min(lo, f[i]);
    hi = std::max(hi, f[i]);
  }
  const int kind = std::uniform_int_distribution<int>(0, 3)(rng);  // none, min, max, both
  if (kind & 1) {
    options.min_normal_force = 0.9 * lo;
  }
  if (kind & 2) {
    options.max_normal_force = 1.1 * hi;
  }
}

struct SweepProblem {
  Vector vector;
  std::optional<bool> feasible;
};

/** Even indices: a wrench held by interior forces (feasible); odd: a random wrench (unknown). */
SweepProblem random_problem(std::mt19937_64& rng, int index) {
  std::uniform_int_distribution<int> pick(0, 1);
  SweepProblem out;
  Vector& v = out.vector;
  v.name = "sweep_" + std::to_string(index);
  v.num_contacts = 2 + static_cast<std::size_t>(pick(rng));
  v.options.pyramid_faces = static_cast<uint32_t>(std::uniform_int_distribution<int>(3, 5)(rng));
  v.options.friction_model = static_cast<uint32_t>(pick(rng));
  for (std::size_t i = 0; i < v.num_contacts; ++i) {
    v.contacts.push_back(random_contact(rng, pick(rng) == 0));
    v.friction.push_back(v.contacts.back().friction);
  }
  const Vec f = interior_forces(rng, v);
  bracket_normal_forces(rng, f, v.options);
  Wrench w = -grasp_matrix(v.contacts) * f;
  if (index % 2 == 1) {
    std::normal_distribution<double> normal;
    for (Eigen::Index k = 0; k < 6; ++k) {
      w[k] = normal(rng);
    }
  } else {
    out.feasible = true;
  }
  Eigen::Map<Wrench>(v.wrench.data()) = w;
  return out;
}

TEST(RandomSweep, SmallProblemsAgreeWithEigenModelAndEnumeration) {
  std::mt19937_64 rng(20240531);
  for (int index = 0; index < 400; ++index) {
    const SweepProblem problem = random_problem(rng, index);
    check_case(problem.vector, problem.feasible);
    if (::testing::Test::HasFailure()) {
      break;  // one problem's report is enough to debug; 400 would bury it
    }
  }
}

TEST(GraspMatrix, RandomContactsMatchEigenModel) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<GfContact> contacts;
    for (int i = 0; i < 4; ++i) {
      contacts.push_back(random_contact(rng, i % 2 == 0));
    }
    const graspforce::Solver solver(contacts);
    const std::vector<double> lib = solver.grasp_matrix();
    const Eigen::Map<const Grasp> g(lib.data(), 6, 12);
    ASSERT_LE((g - grasp_matrix(contacts)).cwiseAbs().maxCoeff(), 1e-12) << "trial " << trial;
  }
}

GfContact contact_with(const Eigen::Vector3d& normal, const Eigen::Vector3d& tangent) {
  GfContact c{};
  for (int k = 0; k < 3; ++k) {
    c.normal[k] = normal[k];
    c.tangent[k] = tangent[k];
  }
  c.friction = 0.5;
  return c;
}

TEST(ReferenceModel, FramesFollowTheDocumentedRules) {
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  // Least aligned axis, lowest index on ties: x-normal -> y; (1,1,0) -> z; (1,1,1) -> x.
  const Eigen::Matrix3d fx = contact_frame(contact_with(Eigen::Vector3d(2, 0, 0), zero));
  EXPECT_TRUE(fx.col(1).isApprox(Eigen::Vector3d::UnitY()));
  EXPECT_TRUE(fx.col(2).isApprox(Eigen::Vector3d::UnitZ()));
  const Eigen::Matrix3d fxy = contact_frame(contact_with(Eigen::Vector3d(1, 1, 0), zero));
  EXPECT_TRUE(fxy.col(1).isApprox(Eigen::Vector3d::UnitZ()));
  const Eigen::Matrix3d fxyz = contact_frame(contact_with(Eigen::Vector3d(1, 1, 1), zero));
  EXPECT_NEAR(fxyz.col(1).dot(Eigen::Vector3d(1, -0.5, -0.5).normalized()), 1.0, 1e-15);
  // A skewed tangent is Gram-Schmidt'ed; the frame is orthonormal and right-handed.
  const Eigen::Matrix3d skew = contact_frame(contact_with(Eigen::Vector3d(0, 0, 3), Eigen::Vector3d(1, 0, 1)));
  EXPECT_TRUE(skew.col(1).isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_TRUE((skew.transpose() * skew).isIdentity(1e-15));
  EXPECT_NEAR(skew.determinant(), 1.0, 1e-15);
}

}  // namespace
}  // namespace gftest
