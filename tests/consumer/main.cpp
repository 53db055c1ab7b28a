// A C++ user of the installed headers: the wrapper on the report's Example 1.
#include <graspforce.hpp>

#include <cmath>
#include <cstdio>

int main() {
  const double s = std::sqrt(3.0);
  graspforce::Solver solver({
      {{0.5, 1.5 * s, 0}, {-s / 2, -0.5, 0}, {0.5, -s / 2, 0}, 0.3},
      {{-1, 0, 0}, {1, 0, 0}, {0, 1, 0}, 0.3},
      {{0.5, -1.5 * s, 0}, {-s / 2, 0.5, 0}, {0.5, s / 2, 0}, 0.3},
  });
  solver.set_wrench({0, 0, -1, 0, 0, 0});
  const GfReport report = solver.solve();
  std::printf("graspforce %s: ||f|| = %.10f\n", gf_version(), report.force_norm);
  return report.status == GF_OK ? 0 : 1;
}
