// The Ferrari-Canny epsilon of the pyramid models against an independent convex hull (Debian's
// qhull, reentrant libqhull_r) of the primitive wrenches, on seeded random grasps: the L1 space is
// the hull of the union of every contact's edge wrenches, the L-infinity space the hull of all
// (m + 1)^n sums of one edge wrench (or none) per contact; for soft fingers' pyramids (L1) the
// hull of their vertex wrenches, the vertices found here by brute force over the face grid.
// epsilon = the smallest distance from the origin to a hull facet.
#include "graspforce.h"

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <random>
#include <vector>

namespace gftest {
namespace {

using Vec3 = Eigen::Vector3d;
using Wrench = Eigen::Matrix<double, 6, 1>;
const double kPi = std::acos(-1.0);

struct Grasp {
  std::vector<GfContact> contacts;
  uint32_t model;
  uint32_t faces;
  double torque_scale;
};

/** n contacts on a random ellipsoid (inward normals, random first tangents), mu in [0.6, 1.5]. */
Grasp random_grasp(std::mt19937_64& rng, std::size_t n, uint32_t model, uint32_t faces) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), axis(0.5, 1.5), mu(0.6, 1.5);
  const Vec3 axes(axis(rng), axis(rng), axis(rng));
  Grasp g{{}, model, faces, axis(rng)};
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 d(u(rng), u(rng), u(rng));
    d.normalize();
    const Vec3 p = d.cwiseProduct(axes);
    const Vec3 normal = -d.cwiseQuotient(axes.cwiseProduct(axes)).normalized();
    const Vec3 t1 = normal.cross(Vec3(u(rng), u(rng), u(rng))).normalized();
    g.contacts.push_back({{p.x(), p.y(), p.z()}, {normal.x(), normal.y(), normal.z()}, {t1.x(), t1.y(), t1.z()}, mu(rng)});
  }
  return g;
}

/** Contact i's edge wrenches [e; p x e / torque_scale], e = n + R (cos phi t1 + sin phi t2). */
std::vector<Wrench> edge_wrenches(const Grasp& g, std::size_t i) {
  const GfContact& c = g.contacts[i];
  const Vec3 p(c.position), n(c.normal), t1(c.tangent);
  const Vec3 t2 = n.cross(t1);
  const double m = g.faces, half = kPi / m;
  const double mu_face = g.model == GF_FRICTION_MODEL_INNER_PYRAMID ? c.friction * std::cos(half) : c.friction;
  const double r = mu_face / std::cos(half);
  std::vector<Wrench> out;
  for (uint32_t j = 0; j < g.faces; ++j) {
    const double phi = (2.0 * j + 1.0) * half;
    const Vec3 e = n + r * (std::cos(phi) * t1 + std::sin(phi) * t2);
    Wrench w;
    w << e, p.cross(e) / g.torque_scale;
    out.push_back(w);
  }
  return out;
}

/** Smallest distance from the origin to a facet of the hull of `points` (negative: outside);
 *  NAN when qhull fails (a flat point set). */
double hull_epsilon(std::vector<double> points) {
  qhT qh_qh;
  qhT* qh = &qh_qh;
  qh_zero(qh, stderr);
  char options[] = "qhull Qt Q12";
  const int count = static_cast<int>(points.size() / 6);
  const int failed = qh_new_qhull(qh, 6, count, points.data(), False, options, nullptr, nullptr);
  double eps = NAN;
  if (!failed) {
    eps = INFINITY;
    facetT* facet;
    FORALLfacets { eps = std::min(eps, -facet->offset); }
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong, totlong;
  qh_memfreeshort(qh, &curlong, &totlong);
  return eps;
}

std::vector<double> l1_points(const Grasp& g) {
  std::vector<double> pts;
  for (std::size_t i = 0; i < g.contacts.size(); ++i) {
    for (const Wrench& w : edge_wrenches(g, i)) pts.insert(pts.end(), w.data(), w.data() + 6);
  }
  return pts;
}

std::vector<double> linf_points(const Grasp& g) {
  std::vector<std::vector<Wrench>> options;
  for (std::size_t i = 0; i < g.contacts.size(); ++i) {
    std::vector<Wrench> e = edge_wrenches(g, i);
    e.push_back(Wrench::Zero());
    options.push_back(e);
  }
  std::vector<double> pts;
  std::vector<std::size_t> pick(options.size(), 0);
  while (true) {
    Wrench sum = Wrench::Zero();
    for (std::size_t i = 0; i < options.size(); ++i) sum += options[i][pick[i]];
    pts.insert(pts.end(), sum.data(), sum.data() + 6);
    std::size_t k = 0;
    while (k < pick.size() && ++pick[k] == options[k].size()) pick[k++] = 0;
    if (k == pick.size()) break;
  }
  return pts;
}

/** The library's epsilon bounds for a grasp. */
std::array<double, 2> library_epsilon(const Grasp& g, uint32_t norm) {
  GfOptions o = gf_options_default();
  o.friction_model = g.model;
  o.pyramid_faces = g.faces;
  GfSolver* s = nullptr;
  EXPECT_EQ(gf_solver_create(g.contacts.data(), g.contacts.size(), &o, &s), GF_OK);
  std::array<double, 2> b{NAN, NAN};
  EXPECT_EQ(gf_solver_epsilon_quality(s, norm, g.torque_scale, &b[0], &b[1]), GF_OK) << gf_solver_last_error(s);
  gf_solver_destroy(s);
  return b;
}

/** Compares on `cases` grasps; returns how many had a positive epsilon. */
int compare(uint32_t norm, int cases, std::size_t min_n, std::size_t max_n, uint32_t max_faces, uint64_t seed) {
  std::mt19937_64 rng(seed);
  int positive = 0;
  for (int k = 0; k < cases; ++k) {
    const std::size_t n = min_n + rng() % (max_n - min_n + 1);
    const uint32_t faces = 3 + rng() % (max_faces - 2);
    const uint32_t model = k % 2 ? GF_FRICTION_MODEL_INNER_PYRAMID : GF_FRICTION_MODEL_OUTER_PYRAMID;
    const Grasp g = random_grasp(rng, n, model, faces);
    const double hull = hull_epsilon(norm == GF_QUALITY_L1 ? l1_points(g) : linf_points(g));
    const std::array<double, 2> b = library_epsilon(g, norm);
    // Exact: the bounds meet to 1e-12 of the value (or the round-off 1e-14 of unit-size wrenches).
    EXPECT_LE(b[1] - b[0], 1e-12 * b[1] + 1e-14) << "case " << k;
    if (!(hull > 1e-12)) {
      // Not force closure (the origin is outside the hull, on it to round-off, or the hull is flat).
      EXPECT_LE(b[1], 1e-12) << "case " << k << " hull " << hull;
      continue;
    }
    ++positive;
    EXPECT_NEAR(b[0], hull, 1e-9 * hull + 1e-14) << "case " << k << " n " << n << " m " << faces;
  }
  return positive;
}

TEST(Epsilon, L1PyramidsMatchTheHullOfTheEdgeWrenches) {
  const int positive = compare(GF_QUALITY_L1, 300, 4, 6, 8, 0x65707331);
  EXPECT_GE(positive, 200);
}

TEST(Epsilon, LinfPyramidsMatchTheHullOfAllSums) {
  const int positive = compare(GF_QUALITY_LINF, 300, 3, 4, 5, 0x65707332);
  EXPECT_GE(positive, 200);
}

TEST(Epsilon, ExactConeIntervalMeetsTheFinePyramidBounds) {
  // The inscribed and circumscribed 48-faced pyramids bracket the cone (their spaces inside and
  // around the cone's): the cone's interval, 1e-6 of its upper bound wide, must meet
  // [inner, outer], which shrinks to the cone's epsilon as the pyramids get finer.
  std::mt19937_64 rng(0x65707333);
  int positive = 0;
  for (int k = 0; k < 20; ++k) {
    Grasp g = random_grasp(rng, 3, GF_FRICTION_MODEL_INNER_PYRAMID, 48);
    const double inner = hull_epsilon(l1_points(g));
    g.model = GF_FRICTION_MODEL_OUTER_PYRAMID;
    const double outer = hull_epsilon(l1_points(g));
    g.model = GF_FRICTION_MODEL_EXACT_CONE;
    const std::array<double, 2> b = library_epsilon(g, GF_QUALITY_L1);
    if (!(inner > 1e-12)) continue;
    ++positive;
    // The cone's interval is certified to 1e-6 of its upper bound.
    EXPECT_LE(b[1] - b[0], 1e-6 * b[1]) << "case " << k;
    EXPECT_LE(inner, b[1] * (1 + 1e-9)) << "case " << k;
    EXPECT_LE(b[0], outer * (1 + 1e-9)) << "case " << k;
  }
  EXPECT_GE(positive, 10);
}

/** Vertices of the soft finger's polytope {x : c . x <= 1} over the documented face grid (m
 *  azimuths 2 pi k / m on the latitudes -pi/2 + l pi / (2q), q = ceil(m / 4), strictly between
 *  the poles, and the two poles), by brute force over every triple of faces. */
std::vector<Vec3> soft_vertices(uint32_t m) {
  const uint32_t q = (m + 3) / 4;
  std::vector<Vec3> faces{Vec3(0, 0, -1), Vec3(0, 0, 1)};
  for (uint32_t l = 1; l < 2 * q; ++l) {
    const double lat = -kPi / 2 + l * kPi / (2.0 * q);
    for (uint32_t k = 0; k < m; ++k) {
      const double az = 2 * kPi * k / m;
      faces.emplace_back(std::cos(lat) * std::cos(az), std::cos(lat) * std::sin(az), std::sin(lat));
    }
  }
  std::vector<Vec3> out;
  for (std::size_t a = 0; a < faces.size(); ++a) {
    for (std::size_t b = a + 1; b < faces.size(); ++b) {
      for (std::size_t c = b + 1; c < faces.size(); ++c) {
        Eigen::Matrix3d rows;
        rows << faces[a].transpose(), faces[b].transpose(), faces[c].transpose();
        if (std::abs(rows.determinant()) < 1e-9) continue;
        const Vec3 v = rows.partialPivLu().solve(Vec3::Ones());
        bool inside = true;
        for (const Vec3& f : faces) inside = inside && f.dot(v) <= 1 + 1e-9;
        if (inside) out.push_back(v);
      }
    }
  }
  return out;
}

TEST(Epsilon, L1SoftPyramidsMatchTheHullOfTheVertexWrenches) {
  // Soft fingers (torsion gamma, the moment tau about the normal): the L1 space is the hull of
  // each contact's vertex wrenches [f; p x f + tau n] / (1, torque_scale), f = n + ft1 t1 + ft2 t2,
  // (ft1, ft2, mu tau / gamma) = mu' v over the polytope's vertices v; mu' = mu (outer) or mu / R
  // (inner, R the largest vertex radius).
  std::mt19937_64 rng(0x65707334);
  std::uniform_real_distribution<double> torsion(0.05, 0.3);
  int positive = 0;
  for (int k = 0; k < 200; ++k) {
    const uint32_t faces = 3 + rng() % 6;
    const uint32_t model = k % 2 ? GF_FRICTION_MODEL_INNER_PYRAMID : GF_FRICTION_MODEL_OUTER_PYRAMID;
    const Grasp g = random_grasp(rng, 2 + rng() % 2, model, faces);
    const std::vector<Vec3> vertices = soft_vertices(faces);
    double radius = 0;
    for (const Vec3& v : vertices) radius = std::max(radius, v.norm());
    std::vector<GfContactModel> models;
    std::vector<double> pts;
    for (const GfContact& c : g.contacts) {
      const double gamma = torsion(rng);
      models.push_back({GF_CONTACT_SOFT, gamma});
      const Vec3 p(c.position), n(c.normal), t1(c.tangent);
      const Vec3 t2 = n.cross(t1);
      const double mu_face = model == GF_FRICTION_MODEL_INNER_PYRAMID ? c.friction / radius : c.friction;
      for (const Vec3& v : vertices) {
        const Vec3 f = n + mu_face * (v.x() * t1 + v.y() * t2);
        const double tau = gamma / c.friction * mu_face * v.z();
        Wrench w;
        w << f, (p.cross(f) + tau * n) / g.torque_scale;
        pts.insert(pts.end(), w.data(), w.data() + 6);
      }
    }
    const double hull = hull_epsilon(pts);
    GfOptions o = gf_options_default();
    o.friction_model = g.model;
    o.pyramid_faces = g.faces;
    GfSolver* s = nullptr;
    ASSERT_EQ(gf_solver_create_with_models(g.contacts.data(), models.data(), g.contacts.size(), &o, &s), GF_OK);
    std::array<double, 2> b{NAN, NAN};
    EXPECT_EQ(gf_solver_epsilon_quality(s, GF_QUALITY_L1, g.torque_scale, &b[0], &b[1]), GF_OK)
        << gf_solver_last_error(s);
    gf_solver_destroy(s);
    EXPECT_LE(b[1] - b[0], 1e-12 * b[1] + 1e-14) << "case " << k;
    if (!(hull > 1e-12)) {
      EXPECT_LE(b[1], 1e-12) << "case " << k << " hull " << hull;
      continue;
    }
    ++positive;
    EXPECT_NEAR(b[0], hull, 1e-9 * hull + 1e-14) << "case " << k << " m " << faces;
  }
  // Two or three soft fingers on an ellipsoid: about half the grasps are force closure.
  EXPECT_GE(positive, 80);
}

}  // namespace
}  // namespace gftest
