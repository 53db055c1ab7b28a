#include "reference.hpp"

#include <algorithm>
#include <cmath>

namespace gftest {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Vector3d vec3(const double v[3]) { return Eigen::Vector3d(v[0], v[1], v[2]); }

Eigen::Vector3d automatic_tangent_seed(const Eigen::Vector3d& n) {
  Eigen::Index least = 0;
  for (Eigen::Index k = 1; k < 3; ++k) {
    if (std::abs(n[k]) < std::abs(n[least])) {  // strict: the lowest index wins ties
      least = k;
    }
  }
  return Eigen::Vector3d::Unit(least);
}

/** C(n, k) summed over k = 0..kmax, saturating at cap + 1. */
std::size_t subset_count(std::size_t n, std::size_t kmax, std::size_t cap) {
  std::size_t total = 0;
  double binom = 1.0;
  for (std::size_t k = 0; k <= kmax && k <= n; ++k) {
    total += static_cast<std::size_t>(binom + 0.5);
    if (total > cap) {
      return cap + 1;
    }
    binom = binom * static_cast<double>(n - k) / static_cast<double>(k + 1);
  }
  return total;
}

/** Advances idx (increasing indices into 0..n-1) to the next k-combination; false after the last. */
bool next_combination(std::vector<Eigen::Index>& idx, Eigen::Index n) {
  const auto k = static_cast<Eigen::Index>(idx.size());
  for (Eigen::Index i = k - 1; i >= 0; --i) {
    if (idx[static_cast<std::size_t>(i)] < n - k + i) {
      ++idx[static_cast<std::size_t>(i)];
      for (Eigen::Index j = i + 1; j < k; ++j) {
        idx[static_cast<std::size_t>(j)] = idx[static_cast<std::size_t>(j - 1)] + 1;
      }
      return true;
    }
  }
  return false;
}

/** The problem in h-space (f = f_p + N h): rows R h <= b with R = A N, b = c - A f_p. */
struct ReducedRows {
  Matrix r;
  Vec b;
};

/**
 * The candidate of one active set S: min ||h||^2 with R_S h = b_S. With R_S = U S V^T,
 * h = V S^-1 U^T b_S and the multipliers of 2h + R_S^T lambda = 0 are lambda = -2 U S^-2 U^T b_S.
 * Empty when the rows of S are dependent (an independent subset gives the same point) or a
 * multiplier is negative (not a KKT point).
 */
std::optional<Vec> candidate(const ReducedRows& rows, const std::vector<Eigen::Index>& active, double tol) {
  const auto k = static_cast<Eigen::Index>(active.size());
  if (k == 0) {
    return Vec::Zero(rows.r.cols());
  }
  Matrix rs(k, rows.r.cols());
  Vec bs(k);
  for (Eigen::Index i = 0; i < k; ++i) {
    rs.row(i) = rows.r.row(active[static_cast<std::size_t>(i)]);
    bs[i] = rows.b[active[static_cast<std::size_t>(i)]];
  }
  const Eigen::JacobiSVD<Matrix> svd(rs, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Vec& s = svd.singularValues();
  if (s[k - 1] <= 1e-9 * std::max(1.0, s[0])) {
    return std::nullopt;
  }
  const Vec ub = svd.matrixU().transpose() * bs;
  const Vec lambda = -2.0 * svd.matrixU() * ub.cwiseQuotient(s.cwiseAbs2());
  if (lambda.minCoeff() < -tol) {
    return std::nullopt;
  }
  return Vec(svd.matrixV() * ub.cwiseQuotient(s));
}

}  // namespace

Eigen::Matrix3d contact_frame(const GfContact& contact) {
  const Eigen::Vector3d n = vec3(contact.normal).normalized();
  const Eigen::Vector3d given = vec3(contact.tangent);
  const Eigen::Vector3d seed = given.isZero(0.0) ? automatic_tangent_seed(n) : given.normalized();
  const Eigen::Vector3d t1 = (seed - seed.dot(n) * n).normalized();
  Eigen::Matrix3d frame;
  frame << n, t1, n.cross(t1);
  return frame;
}

Grasp grasp_matrix(const std::vector<GfContact>& contacts) {
  Grasp g(6, 3 * static_cast<Eigen::Index>(contacts.size()));
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const Eigen::Matrix3d e = contact_frame(contacts[i]);
    const Eigen::Vector3d p = vec3(contacts[i].position);
    for (Eigen::Index k = 0; k < 3; ++k) {
      const Eigen::Index col = 3 * static_cast<Eigen::Index>(i) + k;
      g.block<3, 1>(0, col) = e.col(k);
      g.block<3, 1>(3, col) = p.cross(Eigen::Vector3d(e.col(k)));
    }
  }
  return g;
}

Constraints friction_constraints(const std::vector<double>& friction, const GfOptions& options,
                                 const std::vector<double>& min_normal_force,
                                 const std::vector<double>& max_normal_force) {
  const auto n = static_cast<Eigen::Index>(friction.size());
  const Eigen::Index m = is_cone(options) ? 0 : options.pyramid_faces;
  Eigen::Index rows = n * m;
  for (std::size_t i = 0; i < friction.size(); ++i) {
    rows += (min_normal_force[i] > 0.0 ? 1 : 0) + (std::isfinite(max_normal_force[i]) ? 1 : 0);
  }
  const double shrink =
      options.friction_model == GF_FRICTION_MODEL_INNER_PYRAMID ? std::cos(kPi / static_cast<double>(m)) : 1.0;
  Constraints con{Matrix::Zero(rows, 3 * n), Vec::Zero(rows)};
  Eigen::Index row = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto ci = static_cast<std::size_t>(i);
    const double mu = shrink * friction[ci];
    for (Eigen::Index k = 0; k < m; ++k, ++row) {
      const double theta = 2.0 * kPi * static_cast<double>(k) / static_cast<double>(m);
      con.a.block<1, 3>(row, 3 * i) << -mu, std::cos(theta), std::sin(theta);
    }
    if (min_normal_force[ci] > 0.0) {  // fn >= fmin
      con.a(row, 3 * i) = -1.0;
      con.c[row++] = -min_normal_force[ci];
    }
    if (std::isfinite(max_normal_force[ci])) {  // fn <= fmax
      con.a(row, 3 * i) = 1.0;
      con.c[row++] = max_normal_force[ci];
    }
  }
  return con;
}

bool is_cone(const GfOptions& options) { return options.friction_model == GF_FRICTION_MODEL_EXACT_CONE; }

double model_violation(const Constraints& con, const std::vector<double>& friction, const GfOptions& options,
                       const Vec& f) {
  double worst = con.a.rows() > 0 ? (con.a * f - con.c).maxCoeff() : -INFINITY;
  for (std::size_t i = 0; is_cone(options) && i < friction.size(); ++i) {
    const Eigen::Vector3d fi = f.segment<3>(3 * static_cast<Eigen::Index>(i));
    worst = std::max(worst, fi.tail<2>().norm() - friction[i] * fi[0]);
  }
  return worst;
}

Reduction reduce(const Grasp& g, const Wrench& w) {
  const Eigen::JacobiSVD<Matrix> svd(g, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Vec& s = svd.singularValues();
  Reduction red;
  while (red.rank < s.size() && s[red.rank] > kRankTolerance * s[0]) {
    ++red.rank;
  }
  const Eigen::Index r = red.rank;
  const Matrix u = svd.matrixU().leftCols(r);
  const Matrix v = svd.matrixV().leftCols(r);
  red.fp = -(v * (u.transpose() * w).cwiseQuotient(s.head(r)));
  red.null_basis = svd.matrixV().rightCols(g.cols() - r);
  red.range_residual = (g * red.fp + w).norm();
  return red;
}

bool in_range(const Grasp& g, const Wrench& w, const Reduction& red) {
  return red.range_residual <= 1e-9 * (w.norm() + g.norm() * red.fp.norm());
}

std::optional<Enumeration> enumerate_optimum(const Reduction& red, const Constraints& con, std::size_t max_subsets) {
  const Eigen::Index rows = con.a.rows();
  const Eigen::Index d = red.null_basis.cols();
  Enumeration out;
  out.subsets = subset_count(static_cast<std::size_t>(rows), static_cast<std::size_t>(d), max_subsets);
  if (out.subsets > max_subsets) {
    return std::nullopt;
  }
  const ReducedRows reduced{con.a * red.null_basis, con.c - con.a * red.fp};
  const double tol = 1e-9 * (1.0 + red.fp.norm());
  for (Eigen::Index k = 0; k <= std::min(d, rows); ++k) {
    std::vector<Eigen::Index> active(static_cast<std::size_t>(k));
    for (Eigen::Index i = 0; i < k; ++i) {
      active[static_cast<std::size_t>(i)] = i;
    }
    do {
      const std::optional<Vec> h = candidate(reduced, active, tol);
      if (h && (reduced.r * *h - reduced.b).maxCoeff() <= tol) {
        ++out.candidates;
        const Vec f = red.fp + red.null_basis * *h;
        if (!out.optimum || f.squaredNorm() < out.optimum->squaredNorm()) {
          out.optimum = f;
        }
      }
    } while (next_combination(active, rows));
  }
  return out;
}

}  // namespace gftest
