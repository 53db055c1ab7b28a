#include "harness.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace gftest {
namespace {

// Enumeration stays fast (also in Debug under ASan) up to this many active sets: every problem with
// 3 contacts and up to 14 rows per contact, which includes the report's examples (m = 12).
constexpr std::size_t kMaxSubsets = 20000;

Grasp given_grasp_matrix(const Vector& v) {
  return Eigen::Map<const Grasp>(v.grasp_matrix.data(), 6, static_cast<Eigen::Index>(num_forces(v)));
}

void update(double& worst_value, double value) { worst_value = std::max(worst_value, value); }

void check_grasp_matrix(const Vector& v, const graspforce::Solver& solver, const Problem& p) {
  const std::vector<double> lib = solver.grasp_matrix();
  const Eigen::Map<const Grasp> g(lib.data(), 6, static_cast<Eigen::Index>(solver.num_forces()));
  const double error = (g - p.g_model).cwiseAbs().maxCoeff();
  if (v.contacts.empty()) {
    EXPECT_EQ(error, 0.0) << "the given grasp matrix must be used verbatim";
  } else {
    EXPECT_LE(error, 1e-12) << "library G vs Eigen G";
  }
  update(worst().grasp_matrix, error);
}

/** (b): the structure every equilibrium solution has, and the f = f_p shortcut. */
void check_closed_form(const Problem& p, const Vec& f) {
  const double scale = p.w.norm() + p.g.norm() * f.norm();
  const double equilibrium = (p.g * f + p.w).norm() / scale;
  EXPECT_LE(equilibrium, 1e-9) << "G f = -w";
  const Matrix& n = p.red.null_basis;
  const Vec h = n.transpose() * (f - p.red.fp);
  const double off_null = (f - p.red.fp - n * h).norm() / (1.0 + f.norm());
  EXPECT_LE(off_null, 1e-9) << "f - f_p must lie in null(G)";
  const double pythagoras = std::abs(f.squaredNorm() - p.red.fp.squaredNorm() - h.squaredNorm()) /
                            std::max(f.squaredNorm(), 1e-300);
  EXPECT_LE(pythagoras, 1e-9) << "||f||^2 = ||f_p||^2 + ||h||^2";
  update(worst().equilibrium, equilibrium);
  update(worst().null_space, off_null);
  update(worst().pythagoras, pythagoras);
  if (model_violation(p.con, p.friction, p.models, p.options, p.red.fp) <= 0.0) {
    const double gap = (f - p.red.fp).norm() / (1.0 + p.red.fp.norm());
    EXPECT_LE(gap, 1e-9) << "f_p satisfies the friction model, so it is the optimum";
    update(worst().particular, gap);
    ++worst().particular_cases;
  }
}

/** (c): the optimum of the enumeration, when it is affordable; returns its verdict. */
std::optional<bool> check_enumeration(const Problem& p, const Solution& s) {
  if (!p.in_range) {
    return false;
  }
  if (is_cone(p.options)) {
    return std::nullopt;
  }
  const std::optional<Enumeration> e = enumerate_optimum(p.red, p.con, kMaxSubsets);
  if (!e) {
    return std::nullopt;
  }
  ++worst().enumerated;
  if (e->optimum && s.variables) {
    const Vec& best = *e->optimum;
    const double gap = std::abs(s.variables->squaredNorm() - best.squaredNorm()) / std::max(best.squaredNorm(), 1e-300);
    const double force_gap = (*s.variables - best).norm() / (1.0 + best.norm());
    EXPECT_LE(gap, 1e-9) << "objective vs enumeration of " << e->subsets << " active sets";
    EXPECT_LE(force_gap, 1e-8) << "forces vs enumeration (the optimum is unique)";
    update(worst().objective_gap, gap);
    update(worst().force_gap, force_gap);
  }
  return e->optimum.has_value();
}

/**
 * ||f|| of the library's optimum for the case with a 256-faced pyramid (32 with a soft finger, whose
 * pyramid has 482 faces then); infinite if infeasible.
 */
double pyramid_norm(Vector v, uint32_t model) {
  const std::vector<GfContactModel> models = contact_models(v);
  const bool soft = std::any_of(models.begin(), models.end(), [](const GfContactModel& m) { return m.kind == GF_CONTACT_SOFT; });
  v.options.friction_model = model;
  v.options.pyramid_faces = soft ? 32 : 256;
  graspforce::Solver solver = library_solver(v);
  const GfReport report = solver.solve();
  return report.status == GF_OK ? report.force_norm : INFINITY;
}

/** Inner pyramid within the cone within the outer pyramid: so are their minimum norms. */
void check_cone_between_pyramids(const Vector& v, double norm) {
  const double outer = pyramid_norm(v, GF_FRICTION_MODEL_OUTER_PYRAMID);
  const double inner = pyramid_norm(v, GF_FRICTION_MODEL_INNER_PYRAMID);
  EXPECT_LE(outer, norm * (1.0 + 1e-9)) << "outer pyramid optimum above the cone's";
  EXPECT_LE(norm, inner * (1.0 + 1e-9)) << "cone optimum above the inner pyramid's";
  update(worst().cone_bracket, std::max({0.0, outer - norm, norm - inner}) / norm);
  ++worst().cone_cases;
}

void check_verdict(const Solution& s, std::optional<bool> feasible) {
  if (!feasible) {
    EXPECT_TRUE(s.report.status == GF_OK || s.report.status == GF_INFEASIBLE) << gf_status_string(s.report.status);
    return;
  }
  EXPECT_EQ(s.report.status, *feasible ? GF_OK : GF_INFEASIBLE) << gf_status_string(s.report.status);
}

}  // namespace

Problem reference_problem(const Vector& v) {
  Problem p;
  p.models = contact_models(v);
  p.g_model = v.contacts.empty() ? given_grasp_matrix(v) : grasp_matrix(v.contacts, p.models);
  p.scale = objective_scale(v.friction, p.models);
  p.g = p.g_model * p.scale.cwiseInverse().asDiagonal();
  p.w = Eigen::Map<const Wrench>(v.wrench.data());
  p.friction = v.friction;
  p.options = v.options;
  const auto [min_normal_force, max_normal_force] = normal_force_limits(v);
  p.con = friction_constraints(v.friction, p.models, v.options, min_normal_force, max_normal_force);
  p.red = reduce(p.g, p.w);
  p.in_range = in_range(p.g, p.w, p.red);
  return p;
}

graspforce::Solver library_solver(const Vector& v) {
  const std::vector<GfContactModel> models = contact_models(v);
  graspforce::Solver solver =
      v.contacts.empty() ? graspforce::Solver::from_grasp_matrix_with_models(v.grasp_matrix.data(), v.friction.data(),
                                                                            models.data(), v.num_contacts, v.options)
                         : graspforce::Solver::with_models(v.contacts, models, v.options);
  if (!v.min_normal_force.empty()) {
    const GfStatus set = gf_solver_set_normal_force_limits(solver.handle(), v.min_normal_force.data(),
                                                           v.max_normal_force.data(), v.num_contacts);
    EXPECT_EQ(set, GF_OK) << "per-contact normal-force limits";
  }
  solver.set_wrench(v.wrench);
  return solver;
}

Solution library_solve(graspforce::Solver& solver, const Vec& scale) {
  Solution s;
  s.report = solver.solve();
  Vec f(static_cast<Eigen::Index>(solver.num_forces()));
  const GfStatus held = solver.forces(f.data(), static_cast<std::size_t>(f.size()));
  EXPECT_EQ(held, s.report.status == GF_OK ? GF_OK : GF_NOT_SOLVED) << "forces held after the solve";
  if (held == GF_OK) {
    s.forces = f;
    s.variables = scale.cwiseProduct(f);
  }
  return s;
}

void check_case(const Vector& v, std::optional<bool> feasible) {
  SCOPED_TRACE(v.name);
  const Problem p = reference_problem(v);
  graspforce::Solver solver = library_solver(v);
  check_grasp_matrix(v, solver, p);
  const Solution s = library_solve(solver, p.scale);
  ++worst().cases;
  const std::optional<bool> enumerated = check_enumeration(p, s);
  check_verdict(s, feasible ? feasible : enumerated);
  if (enumerated && feasible) {
    EXPECT_EQ(*enumerated, *feasible) << "the enumeration disagrees with the verdict by construction";
  }
  if (!s.forces) {
    ++worst().infeasible;
    return;
  }
  ++worst().solved;
  const double norm = s.variables->norm();
  EXPECT_NEAR(s.report.force_norm, norm, 1e-12 * norm);
  EXPECT_LE(s.report.model_violation, 1e-9 * norm);
  update(worst().model_violation, s.report.model_violation / norm);
  const double own_violation = model_violation(p.con, p.friction, p.models, p.options, *s.variables);
  EXPECT_LE(own_violation, 1e-9 * norm) << "the model's set (the harness's own rows and cones)";
  update(worst().own_violation, own_violation / norm);
  if (is_cone(v.options)) {
    const double exact = exact_set_violation(p.friction, p.models, *s.forces);
    EXPECT_LE(exact, 1e-9 * norm) << "the exact sets (elliptic soft fingers) at the returned forces";
    update(worst().own_violation, exact / norm);
  }
  check_closed_form(p, *s.variables);
  if (is_cone(v.options)) {
    check_cone_between_pyramids(v, norm);
  }
  if (v.norm) {
    EXPECT_NEAR(norm, v.norm->first, v.norm->second) << "expected norm";
  }
  if (v.forces) {
    const Vec want = Eigen::Map<const Vec>(v.forces->data(), static_cast<Eigen::Index>(v.forces->size()));
    EXPECT_LE((*s.forces - want).cwiseAbs().maxCoeff(), v.tolerance) << "expected forces";
  }
}

Worst& worst() {
  static Worst w;
  return w;
}

namespace {

/** Prints the worst agreement figures after the last test of the process. */
class WorstFiguresPrinter : public ::testing::Environment {
 public:
  void TearDown() override {
    const Worst& w = worst();
    if (w.cases == 0) {
      return;
    }
    std::printf(
        "[ figures  ] %d cases (%d solved, %d infeasible), %d enumerated, %d with feasible f_p\n"
        "[ figures  ] worst |G_lib - G_model| %.3g, ||Gf+w||/scale %.3g, off null(G) %.3g, "
        "Pythagoras %.3g\n"
        "[ figures  ] worst f vs f_p %.3g, objective gap %.3g, force gap %.3g, model violation/||f|| %.3g "
        "(own sets %.3g)\n"
        "[ figures  ] %d exact-cone cases, worst outside [outer, inner] pyramid bracket %.3g\n",
        w.cases, w.solved, w.infeasible, w.enumerated, w.particular_cases, w.grasp_matrix, w.equilibrium,
        w.null_space, w.pythagoras, w.particular, w.objective_gap, w.force_gap, w.model_violation, w.own_violation,
        w.cone_cases, w.cone_bracket);
  }
};

const ::testing::Environment* const kPrinter = ::testing::AddGlobalTestEnvironment(new WorstFiguresPrinter);

}  // namespace

}  // namespace gftest
