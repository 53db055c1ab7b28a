// The shared test vectors (tests/data/vectors.json, grasp format of docs/grasp-format.md) as C API
// inputs: one Vector per case of each grasp.
#ifndef GRASPFORCE_CPP_TESTS_VECTORS_HPP
#define GRASPFORCE_CPP_TESTS_VECTORS_HPP

#include "graspforce.h"

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace gftest {

struct Vector {
  /** "<grasp>_<case>", a valid test name. */
  std::string name;
  /** The grasp the case belongs to. */
  std::string grasp;
  std::size_t num_contacts = 0;
  /** Geometry, when the case gives contacts; empty when it gives a grasp matrix. */
  std::vector<GfContact> contacts;
  /** The given grasp matrix, column-major 6 x num_forces (only when contacts is empty). */
  std::vector<double> grasp_matrix;
  /** Each contact's model; empty means all hard. */
  std::vector<GfContactModel> models;
  /** Friction coefficient of each contact (both forms). */
  std::vector<double> friction;
  /** Uniform normal-force limits live in options; these hold per-contact ones (else empty). */
  std::vector<double> min_normal_force;
  std::vector<double> max_normal_force;
  GfOptions options = gf_options_default();
  std::array<double, 6> wrench{};
  bool feasible = true;
  /** Expected ||f|| and the case's absolute tolerance. */
  std::optional<std::pair<double, double>> norm;
  /** Expected local forces, within `tolerance` each. */
  std::optional<std::vector<double>> forces;
  double tolerance = 0.0;
};

/** Each contact's model of a case (all hard when the case gives none). */
std::vector<GfContactModel> contact_models(const Vector& v);

/** Force components of a model: 3 (hard), 4 (soft), 1 (frictionless). */
std::size_t components(const GfContactModel& model);

/** Length of a case's force vector: the sum of its contacts' components. */
std::size_t num_forces(const Vector& v);

/** Per-contact (min, max) normal-force limits of a case, from either form. */
std::pair<std::vector<double>, std::vector<double>> normal_force_limits(const Vector& v);

/** Every case of the file; throws std::runtime_error (or nlohmann's exceptions) on a malformed file. */
std::vector<Vector> load_vectors(const std::string& path);

/** The cases of the file named by the GRASPFORCE_VECTORS compile definition (loaded once). */
const std::vector<Vector>& shared_vectors();

/** What a list of cases holds, by kind (grasps counted once however many cases they have). */
struct VectorCounts {
  std::size_t grasps = 0;
  std::size_t cases = 0;
  std::size_t infeasible = 0;
  std::size_t with_norm = 0;
  std::size_t with_forces = 0;
  std::size_t matrix_grasps = 0;
  std::size_t matrix_cases = 0;
  std::size_t limited_grasps = 0;
  std::size_t per_contact_limited_grasps = 0;
  std::size_t cone_cases = 0;
  std::size_t soft_grasps = 0;          // grasps with at least one soft finger
  std::size_t frictionless_grasps = 0;  // grasps with at least one frictionless contact
};

VectorCounts count_vectors(const std::vector<Vector>& vectors);

/**
 * What tests/data/vectors.json holds: the same numbers as tests/vectors.rs and
 * python/tests/test_vectors.py (update all three when the file changes).
 */
constexpr VectorCounts kSharedVectorCounts{66, 92, 11, 16, 14, 3, 13, 29, 6, 27, 18, 15};

}  // namespace gftest

#endif
