// The shared test vectors (tests/data/vectors.txt; format in its header) as C API inputs.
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
  std::string name;
  std::size_t num_contacts = 0;
  /** Geometry, when the case gives contacts; empty when it gives a grasp matrix. */
  std::vector<GfContact> contacts;
  /** The given grasp matrix, column-major 6 x 3n (only when contacts is empty). */
  std::vector<double> grasp_matrix;
  /** Friction coefficient of each contact (both forms). */
  std::vector<double> friction;
  GfOptions options = gf_options_default();
  std::array<double, 6> wrench{};
  bool feasible = true;
  /** Expected ||f|| and its absolute tolerance. */
  std::optional<std::pair<double, double>> norm;
};

/** Every case of the file; throws std::runtime_error on a malformed file. */
std::vector<Vector> load_vectors(const std::string& path);

/** The cases of the file named by the GRASPFORCE_VECTORS compile definition (loaded once). */
const std::vector<Vector>& shared_vectors();

}  // namespace gftest

#endif
