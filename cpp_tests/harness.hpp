// The cross-check of one problem: the library (through graspforce.hpp) against the Eigen model.
#ifndef GRASPFORCE_CPP_TESTS_HARNESS_HPP
#define GRASPFORCE_CPP_TESTS_HARNESS_HPP

#include "graspforce.hpp"
#include "reference.hpp"
#include "vectors.hpp"

#include <optional>

namespace gftest {

/**
 * The harness's own view of a case: G, w, friction rows and the reduction, all from Eigen, in the
 * solver's variables f' = D f (objective_scale: a soft finger's torsion as the force tau').
 */
struct Problem {
  /** G as the library must report it (torsion columns [0; n]). */
  Grasp g_model;
  /** G D^-1: the grasp matrix of f', the one the reduction and every check below use. */
  Grasp g;
  Wrench w;
  std::vector<double> friction;
  std::vector<GfContactModel> models;
  /** D's diagonal. */
  Vec scale;
  GfOptions options;
  Constraints con;
  Reduction red;
  bool in_range = false;
};

Problem reference_problem(const Vector& v);

/** A library solver for the case (geometry or grasp matrix form), wrench set. */
graspforce::Solver library_solver(const Vector& v);

/** What the library answered. */
struct Solution {
  GfReport report{};
  /** The forces as the library returns them (tau a moment), when the solve returned GF_OK. */
  std::optional<Vec> forces;
  /** The same in the solver's variables, f' = D f. */
  std::optional<Vec> variables;
};

/** Solves and reads the forces; `scale` is D (objective_scale). */
Solution library_solve(graspforce::Solver& solver, const Vec& scale);

/**
 * Every check of docs/design.md section 1 and the test plan on one case, as gtest expectations:
 * (a) the library's G equals the model's (1e-12), (b) equilibrium, f - f_p in null(G),
 * ||f||^2 = ||f_p||^2 + ||N^T (f - f_p)||^2, f = f_p when f_p is feasible, (c) the optimum and
 * the verdict equal those of the enumeration of active sets (objective to 1e-9 relative); for the
 * exact cone, which enumeration cannot do, the optimum lies between those of the outer and the
 * inner 256-faced pyramids (32 when a soft finger makes the faces many), and the forces satisfy
 * every contact's exact set as documented (the elliptic model for soft fingers). Every check runs
 * in f' = D f, so for soft fingers "||f||" is the solver's objective. `feasible` is the verdict
 * known by construction, if any. Updates the worst figures.
 */
void check_case(const Vector& v, std::optional<bool> feasible);

/** Agreement figures, worst over every case checked in this process (printed at exit). */
struct Worst {
  double grasp_matrix = 0.0;     // max |G_lib - G_model|
  double equilibrium = 0.0;      // max ||G f + w|| / (||w|| + ||G|| ||f||)
  double null_space = 0.0;       // max ||(I - N N^T)(f - f_p)|| / (1 + ||f||)
  double pythagoras = 0.0;       // max | ||f||^2 - ||f_p||^2 - ||N^T(f - f_p)||^2 | / ||f||^2
  double particular = 0.0;       // max ||f - f_p|| / (1 + ||f_p||) where f_p is feasible
  double objective_gap = 0.0;    // max | ||f||^2 - ||f*||^2 | / ||f*||^2 against the enumeration
  double force_gap = 0.0;        // max ||f - f*|| / (1 + ||f*||)
  double model_violation = 0.0;  // max report.model_violation / ||f||
  double own_violation = 0.0;    // max violation of the harness's own sets / ||f||
  double cone_bracket = 0.0;     // max distance of the cone's ||f|| outside [outer, inner] / ||f||
  int cases = 0, solved = 0, infeasible = 0, enumerated = 0, particular_cases = 0, cone_cases = 0;
};

Worst& worst();

}  // namespace gftest

#endif
