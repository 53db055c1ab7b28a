// The report's grasp (docs/design.md section 2) for the C API and wrapper tests.
#ifndef GRASPFORCE_CPP_TESTS_REPORT_GRASP_HPP
#define GRASPFORCE_CPP_TESTS_REPORT_GRASP_HPP

#include "graspforce.h"

#include <array>
#include <cmath>

namespace gftest {

/** The report's contacts, right-handed frames. */
inline std::array<GfContact, 3> report_contacts() {
  const double s3 = std::sqrt(3.0);
  return {{
      {{0.5, 1.5 * s3, 0.0}, {-s3 / 2, -0.5, 0.0}, {0.5, -s3 / 2, 0.0}, 0.3},
      {{-1.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, 0.3},
      {{0.5, -1.5 * s3, 0.0}, {-s3 / 2, 0.5, 0.0}, {0.5, s3 / 2, 0.0}, 0.3},
  }};
}

constexpr std::array<double, 6> kEx1Wrench = {0.0, 0.0, -1.0, 0.0, 0.0, 0.0};
constexpr std::array<double, 6> kEx2Wrench = {1.0, -2.0, 5.0, -4.0, 1.0, 2.0};
/** Exact optimum of Example 1, outer pyramid, m = 12 (docs/design.md section 2). */
constexpr double kEx1Norm = 2.4872326232;
/** Infeasible once max_normal_force = 1: three contact forces of magnitude at most
 *  sqrt(1 + (0.3 / cos(pi/12))^2) < 1.05 cannot sum to 100. */
constexpr std::array<double, 6> kPull = {0.0, 0.0, 100.0, 0.0, 0.0, 0.0};

}  // namespace gftest

#endif
