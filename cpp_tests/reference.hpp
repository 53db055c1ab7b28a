// An independent model of the problem in Eigen (docs/design.md section 1), written from the documents,
// not from the Rust code: contact frames, grasp matrix, friction rows, the SVD reduction
// f = f_p + N h, and the exact optimum by enumeration of active sets (the report's section 3.2).
#ifndef GRASPFORCE_CPP_TESTS_REFERENCE_HPP
#define GRASPFORCE_CPP_TESTS_REFERENCE_HPP

#include "graspforce.h"
#include "vectors.hpp"

#include <Eigen/Dense>

#include <cstddef>
#include <optional>
#include <vector>

namespace gftest {

using Matrix = Eigen::MatrixXd;
using Vec = Eigen::VectorXd;
using Grasp = Eigen::Matrix<double, 6, Eigen::Dynamic>;
using Wrench = Eigen::Matrix<double, 6, 1>;

/** Relative rank threshold of the reduction: the library's documented RANK_TOLERANCE. */
constexpr double kRankTolerance = 1e-10;

/**
 * The frame [n t1 t2] (as columns) of a contact: n normalised; t1 the given tangent, or the
 * object axis least aligned with n (lowest index on ties), made orthogonal to n; t2 = n x t1.
 */
Eigen::Matrix3d contact_frame(const GfContact& contact);

/**
 * G, 6 x num_forces: a hard contact's column block [[n t1 t2]; [p x n, p x t1, p x t2]], a soft
 * finger's the same and the torsion column [0; n], a frictionless contact's the one column
 * [n; p x n] (docs/design.md section 8). No models: all hard.
 */
Grasp grasp_matrix(const std::vector<GfContact>& contacts, const std::vector<GfContactModel>& models = {});

/**
 * The diagonal D of the solver's variables f' = D f: 1 for every component except a soft finger's
 * torsion, mu / gamma (tau' = mu tau / gamma, a force). The objective is ||D f||^2, the equilibrium
 * G D^-1 f' = -w. With the harness working in f', every check of the hard contacts carries over.
 */
Vec objective_scale(const std::vector<double>& friction, const std::vector<GfContactModel>& models);

/**
 * The inner soft pyramid's shrink: the circumradius R of the outer soft polytope with m azimuths
 * (for mu fn = 1), the largest radius of the vertices where adjacent latitudes' faces meet on the
 * meridian half-way between azimuths (docs/design.md section 8).
 */
double soft_pyramid_circumradius(uint32_t m);

/** The soft pyramid's unit face directions c in (ft1, ft2, tau'): m azimuths on each latitude
 *  strictly between the poles (2 ceil(m/4) - 1 of them), then the two poles. */
std::vector<Eigen::Vector3d> soft_pyramid_directions(uint32_t m);

/**
 * The linear part of the friction model as rows A f <= c: per contact the m pyramid faces (none
 * for the exact cone), then the normal-force limits.
 */
struct Constraints {
  Matrix a;
  Vec c;
};

/**
 * In the variables f' (objective_scale): a hard contact's pyramid rows (outer: mu, inner:
 * mu cos(pi/m)), a soft finger's c . (ft1, ft2, tau') <= mu' fn (outer mu' = mu, inner mu / R), a
 * frictionless contact's fn >= 0 (when no minimum row implies it), and each contact's
 * normal-force limits (a row where min > 0, a row where max is finite).
 */
Constraints friction_constraints(const std::vector<double>& friction, const std::vector<GfContactModel>& models,
                                 const GfOptions& options, const std::vector<double>& min_normal_force,
                                 const std::vector<double>& max_normal_force);

/** Whether the options choose the exact (nonlinear) Coulomb cone. */
bool is_cone(const GfOptions& options);

/**
 * Largest violation of the friction model at f' (negative: strictly inside): a_j . f' - c_j over
 * the rows and, for the exact cone, ||(ft1, ft2)|| - mu fn (hard) or ||(ft1, ft2, tau')|| - mu fn
 * (soft).
 */
double model_violation(const Constraints& con, const std::vector<double>& friction,
                       const std::vector<GfContactModel>& models, const GfOptions& options, const Vec& f);

/**
 * The exact sets at the library's forces f (tau a moment), in force units: for a soft finger
 * mu (sqrt((ft1^2 + ft2^2) / mu^2 + tau^2 / gamma^2) - fn) (the elliptic model), for a hard one
 * ||(ft1, ft2)|| - mu fn, for a frictionless one -fn; the largest over the contacts.
 */
double exact_set_violation(const std::vector<double>& friction, const std::vector<GfContactModel>& models,
                           const Vec& f);

/**
 * Nonnegative least squares min ||A x - b|| over x >= 0 (Lawson and Hanson's active set): the
 * frictionless grasp's reference, independent of the solver's methods.
 */
Vec nnls(const Matrix& a, const Vec& b);

/** The reduction of G f = -w: f = f_p + N h. */
struct Reduction {
  Eigen::Index rank = 0;
  /** Orthonormal basis of null(G), 3n x (3n - rank). */
  Matrix null_basis;
  /** f_p = -G^+ w. */
  Vec fp;
  /** ||G f_p + w||: zero (to round-off) iff w lies in range(G). */
  double range_residual = 0.0;
};

Reduction reduce(const Grasp& g, const Wrench& w);

/** Whether w lies in range(G), with the same relative tolerance as the equilibrium checks. */
bool in_range(const Grasp& g, const Wrench& w, const Reduction& red);

/** Result of the enumeration. */
struct Enumeration {
  /** The optimum; empty when no active set gives a feasible KKT point (infeasible problem). */
  std::optional<Vec> optimum;
  std::size_t subsets = 0;
  std::size_t candidates = 0;
};

/**
 * Exact minimum of ||f||^2 subject to G f = -w and A f <= c: for every set S of at most
 * d = 3n - rank(G) linearly independent rows, the equality-constrained minimiser with rows S tight
 * is a candidate when it is feasible and its multipliers are nonnegative; the KKT point of this
 * strictly convex problem is its optimum. Empty when the subsets would exceed max_subsets.
 */
std::optional<Enumeration> enumerate_optimum(const Reduction& red, const Constraints& con, std::size_t max_subsets);

}  // namespace gftest

#endif
