// How a hand controller calls graspforce: the solver is created once, outside the loop; each tick
// sets the wrench, solves (warm-started from the previous tick) and reads the forces into a
// preallocated buffer. None of the three allocates, and with valid arguments none throws.
//
// The motion is the paper's Example 3: the object turns once about z in 100 samples, so the
// weight's direction in the object frame is (cos a, sin a, 0). Prints per tick the iterations,
// ||f|| and the solve time, then the worst tick against a 1 kHz budget.
//
//   controller_loop            exact dual active-set method (default)
//   controller_loop --report   the paper's dual gradient (alpha = 0.7, eps = 1e-4)
#include "graspforce.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

namespace {

constexpr int kTicks = 100;
constexpr double kTickBudgetUs = 1000.0;  // a 1 kHz control loop

std::vector<GfContact> report_contacts() {
  const double s3 = std::sqrt(3.0);
  return {
      {{0.5, 1.5 * s3, 0.0}, {-s3 / 2, -0.5, 0.0}, {0.5, -s3 / 2, 0.0}, 0.3},
      {{-1.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, 0.3},
      {{0.5, -1.5 * s3, 0.0}, {-s3 / 2, 0.5, 0.0}, {0.5, s3 / 2, 0.0}, 0.3},
  };
}

GfOptions options_for(bool report_method) {
  GfOptions options = gf_options_default();
  if (report_method) {
    options.method = GF_METHOD_DUAL_GRADIENT;
    options.step_size = 0.7;
    options.tolerance = 1e-4;
  }
  return options;
}

/** What the actuators would receive: here only its norm is printed. */
double norm(const std::array<double, 9>& f) {
  double sum = 0.0;
  for (double x : f) {
    sum += x * x;
  }
  return std::sqrt(sum);
}

}  // namespace

int main(int argc, char** argv) {
  const bool report_method = argc > 1 && std::strcmp(argv[1], "--report") == 0;
  graspforce::Solver solver(report_contacts(), options_for(report_method));
  std::array<double, 9> forces{};  // sized once: solver.num_forces() values
  const double pi = std::acos(-1.0);
  double worst_us = 0.0;
  int failures = 0;

  std::printf("%s, %d ticks\n tick  iterations      ||f||   solve [us]\n",
              report_method ? "dual gradient (the paper's)" : "exact dual active set", kTicks);
  for (int tick = 0; tick < kTicks; ++tick) {
    const double a = 2.0 * pi * tick / kTicks;
    const auto start = std::chrono::steady_clock::now();
    solver.set_wrench({std::cos(a), std::sin(a), 0.0, 0.0, 0.0, 0.0});
    const GfReport report = solver.solve();
    const GfStatus status = solver.forces(forces.data(), forces.size());
    const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
    if (status != GF_OK) {
      // A real controller would hold the previous command or ease off here.
      std::printf("%5d  %s\n", tick, gf_status_string(report.status));
      ++failures;
      continue;
    }
    worst_us = std::max(worst_us, us);
    std::printf("%5d  %10u  %9.6f  %11.1f\n", tick, report.iterations, norm(forces), us);
  }
  std::printf("worst tick %.1f us of a %.0f us budget; %d failed ticks\n", worst_us, kTickBudgetUs, failures);
  return failures == 0 ? 0 : 1;
}
