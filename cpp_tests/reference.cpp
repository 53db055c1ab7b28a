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

Grasp grasp_matrix(const std::vector<GfContact>& contacts, const std::vector<GfContactModel>& models) {
  const std::vector<GfContactModel> all =
      models.empty() ? std::vector<GfContactModel>(contacts.size(), GfContactModel{GF_CONTACT_HARD, 0.0}) : models;
  std::vector<Eigen::Matrix<double, 6, 1>> columns;
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const Eigen::Matrix3d e = contact_frame(contacts[i]);
    const Eigen::Vector3d p = vec3(contacts[i].position);
    const Eigen::Index forces = all[i].kind == GF_CONTACT_FRICTIONLESS ? 1 : 3;
    for (Eigen::Index k = 0; k < forces; ++k) {
      Eigen::Matrix<double, 6, 1> column;
      column << e.col(k), p.cross(Eigen::Vector3d(e.col(k)));
      columns.push_back(column);
    }
    if (all[i].kind == GF_CONTACT_SOFT) {  // the moment about the normal: no force, torque n
      Eigen::Matrix<double, 6, 1> column;
      column << Eigen::Vector3d::Zero(), e.col(0);
      columns.push_back(column);
    }
  }
  Grasp g(6, static_cast<Eigen::Index>(columns.size()));
  for (std::size_t c = 0; c < columns.size(); ++c) {
    g.col(static_cast<Eigen::Index>(c)) = columns[c];
  }
  return g;
}

Vec objective_scale(const std::vector<double>& friction, const std::vector<GfContactModel>& models) {
  std::vector<double> d;
  for (std::size_t i = 0; i < models.size(); ++i) {
    d.insert(d.end(), components(models[i]), 1.0);
    if (models[i].kind == GF_CONTACT_SOFT) {
      d.back() = friction[i] / models[i].torsion;
    }
  }
  return Eigen::Map<const Vec>(d.data(), static_cast<Eigen::Index>(d.size()));
}

double soft_pyramid_circumradius(uint32_t m) {
  const uint32_t q = (m + 3) / 4;
  const double delta = kPi / (2.0 * q);
  // Latitude l's face on the half-way meridian: a_l r + b_l z = 1 (the poles: a = 0, b = -+1).
  const auto line = [&](uint32_t l) {
    if (l == 0 || l == 2 * q) {
      return Eigen::Vector2d(0.0, l == 0 ? -1.0 : 1.0);
    }
    const double phi = -kPi / 2.0 + l * delta;
    return Eigen::Vector2d(std::cos(phi) * std::cos(kPi / m), std::sin(phi));
  };
  double radius = 0.0;
  for (uint32_t l = 0; l < 2 * q; ++l) {
    Eigen::Matrix2d a;
    a << line(l).transpose(), line(l + 1).transpose();
    radius = std::max(radius, a.partialPivLu().solve(Eigen::Vector2d::Ones()).norm());
  }
  return radius;
}

std::vector<Eigen::Vector3d> soft_pyramid_directions(uint32_t m) {
  const uint32_t q = (m + 3) / 4;
  const double delta = kPi / (2.0 * q);
  std::vector<Eigen::Vector3d> c;
  for (uint32_t l = 1; l < 2 * q; ++l) {
    const double phi = -kPi / 2.0 + l * delta;
    for (uint32_t k = 0; k < m; ++k) {
      const double theta = 2.0 * kPi * k / m;
      c.emplace_back(std::cos(phi) * std::cos(theta), std::cos(phi) * std::sin(theta), std::sin(phi));
    }
  }
  c.emplace_back(0.0, 0.0, -1.0);
  c.emplace_back(0.0, 0.0, 1.0);
  return c;
}

Constraints friction_constraints(const std::vector<double>& friction, const std::vector<GfContactModel>& models,
                                 const GfOptions& options, const std::vector<double>& min_normal_force,
                                 const std::vector<double>& max_normal_force) {
  const uint32_t m = options.pyramid_faces;
  const bool inner = options.friction_model == GF_FRICTION_MODEL_INNER_PYRAMID;
  const std::vector<Eigen::Vector3d> soft_faces = is_cone(options) ? std::vector<Eigen::Vector3d>{} : soft_pyramid_directions(m);
  const double soft_shrink = inner ? 1.0 / soft_pyramid_circumradius(m) : 1.0;
  const double hard_shrink = inner ? std::cos(kPi / static_cast<double>(m)) : 1.0;
  struct Row {
    std::size_t contact;
    Eigen::Vector4d a;  // on the contact's components (the first `components` entries)
    double c;
  };
  std::vector<Row> rows;
  std::vector<Eigen::Index> offsets;
  Eigen::Index at = 0;
  for (std::size_t i = 0; i < models.size(); ++i) {
    offsets.push_back(at);
    const GfContactModel& model = models[i];
    if (model.kind == GF_CONTACT_HARD && !is_cone(options)) {
      for (uint32_t k = 0; k < m; ++k) {
        const double theta = 2.0 * kPi * static_cast<double>(k) / static_cast<double>(m);
        rows.push_back({i, Eigen::Vector4d(-hard_shrink * friction[i], std::cos(theta), std::sin(theta), 0.0), 0.0});
      }
    } else if (model.kind == GF_CONTACT_SOFT) {
      for (const Eigen::Vector3d& c : soft_faces) {
        rows.push_back({i, Eigen::Vector4d(-soft_shrink * friction[i], c[0], c[1], c[2]), 0.0});
      }
    } else if (model.kind == GF_CONTACT_FRICTIONLESS && !(min_normal_force[i] > 0.0)) {  // fn >= 0
      rows.push_back({i, Eigen::Vector4d(-1.0, 0.0, 0.0, 0.0), 0.0});
    }
    if (min_normal_force[i] > 0.0) {  // fn >= fmin
      rows.push_back({i, Eigen::Vector4d(-1.0, 0.0, 0.0, 0.0), -min_normal_force[i]});
    }
    if (std::isfinite(max_normal_force[i])) {  // fn <= fmax
      rows.push_back({i, Eigen::Vector4d(1.0, 0.0, 0.0, 0.0), max_normal_force[i]});
    }
    at += static_cast<Eigen::Index>(components(model));
  }
  Constraints con{Matrix::Zero(static_cast<Eigen::Index>(rows.size()), at), Vec::Zero(static_cast<Eigen::Index>(rows.size()))};
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const auto row = static_cast<Eigen::Index>(r);
    const auto width = static_cast<Eigen::Index>(components(models[rows[r].contact]));
    con.a.block(row, offsets[rows[r].contact], 1, width) = rows[r].a.head(width).transpose();
    con.c[row] = rows[r].c;
  }
  return con;
}

bool is_cone(const GfOptions& options) { return options.friction_model == GF_FRICTION_MODEL_EXACT_CONE; }

double model_violation(const Constraints& con, const std::vector<double>& friction,
                       const std::vector<GfContactModel>& models, const GfOptions& options, const Vec& f) {
  double worst = con.a.rows() > 0 ? (con.a * f - con.c).maxCoeff() : -INFINITY;
  Eigen::Index at = 0;
  for (std::size_t i = 0; i < models.size(); ++i) {
    const auto width = static_cast<Eigen::Index>(components(models[i]));
    if (is_cone(options) && width > 1) {
      worst = std::max(worst, f.segment(at + 1, width - 1).norm() - friction[i] * f[at]);
    }
    at += width;
  }
  return worst;
}

double exact_set_violation(const std::vector<double>& friction, const std::vector<GfContactModel>& models,
                           const Vec& f) {
  double worst = -INFINITY;
  Eigen::Index at = 0;
  for (std::size_t i = 0; i < models.size(); ++i) {
    const double mu = friction[i];
    const double fn = f[at];
    if (models[i].kind == GF_CONTACT_FRICTIONLESS) {
      worst = std::max(worst, -fn);
    } else if (models[i].kind == GF_CONTACT_SOFT) {
      const double gamma = models[i].torsion;
      const double t1 = f[at + 1], t2 = f[at + 2], tau = f[at + 3];
      worst = std::max(worst, mu * (std::sqrt((t1 * t1 + t2 * t2) / (mu * mu) + tau * tau / (gamma * gamma)) - fn));
    } else {
      worst = std::max(worst, std::hypot(f[at + 1], f[at + 2]) - mu * fn);
    }
    at += static_cast<Eigen::Index>(components(models[i]));
  }
  return worst;
}

Vec nnls(const Matrix& a, const Vec& b) {
  const Eigen::Index n = a.cols();
  Vec x = Vec::Zero(n);
  std::vector<bool> passive(static_cast<std::size_t>(n), false);
  const double tol = 1e-12 * (1.0 + a.norm()) * (1.0 + b.norm());
  const auto solve_passive = [&]() {
    std::vector<Eigen::Index> cols;
    for (Eigen::Index j = 0; j < n; ++j) {
      if (passive[static_cast<std::size_t>(j)]) {
        cols.push_back(j);
      }
    }
    Matrix ap(a.rows(), static_cast<Eigen::Index>(cols.size()));
    for (std::size_t k = 0; k < cols.size(); ++k) {
      ap.col(static_cast<Eigen::Index>(k)) = a.col(cols[k]);
    }
    const Vec zp = ap.completeOrthogonalDecomposition().solve(b);
    Vec z = Vec::Zero(n);
    for (std::size_t k = 0; k < cols.size(); ++k) {
      z[cols[k]] = zp[static_cast<Eigen::Index>(k)];
    }
    return z;
  };
  for (Eigen::Index outer = 0; outer < 3 * n + 10; ++outer) {
    const Vec w = a.transpose() * (b - a * x);
    Eigen::Index best = -1;
    for (Eigen::Index j = 0; j < n; ++j) {
      if (!passive[static_cast<std::size_t>(j)] && w[j] > tol && (best < 0 || w[j] > w[best])) {
        best = j;
      }
    }
    if (best < 0) {
      break;  // KKT: every zero variable's gradient points into x >= 0
    }
    passive[static_cast<std::size_t>(best)] = true;
    for (;;) {
      const Vec z = solve_passive();
      double alpha = 1.0;
      for (Eigen::Index j = 0; j < n; ++j) {
        if (passive[static_cast<std::size_t>(j)] && z[j] <= 0.0) {
          alpha = std::min(alpha, x[j] / (x[j] - z[j]));
        }
      }
      x += alpha * (z - x);
      if (alpha == 1.0) {
        break;
      }
      for (Eigen::Index j = 0; j < n; ++j) {  // the variables the step stopped at leave the passive set
        if (passive[static_cast<std::size_t>(j)] && x[j] <= 1e-15 * (1.0 + x.norm())) {
          passive[static_cast<std::size_t>(j)] = false;
          x[j] = 0.0;
        }
      }
    }
  }
  return x;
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
