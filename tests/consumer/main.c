/* A user of the installed library: solves the report's Example 1 and prints its norm. */
#include <graspforce.h>

#include <math.h>
#include <stdio.h>

int main(void) {
  const double s = sqrt(3.0);
  const GfContact contacts[3] = {
      {{0.5, 1.5 * s, 0}, {-s / 2, -0.5, 0}, {0.5, -s / 2, 0}, 0.3},
      {{-1, 0, 0}, {1, 0, 0}, {0, 1, 0}, 0.3},
      {{0.5, -1.5 * s, 0}, {-s / 2, 0.5, 0}, {0.5, s / 2, 0}, 0.3},
  };
  const double weight[6] = {0, 0, -1, 0, 0, 0};
  GfSolver *solver = NULL;
  GfReport report;
  if (gf_solver_create(contacts, 3, NULL, &solver) != GF_OK || gf_solver_set_wrench(solver, weight) != GF_OK ||
      gf_solver_solve(solver, &report) != GF_OK) {
    printf("failed: %s\n", gf_solver_last_error(solver));
    gf_solver_destroy(solver);
    return 1;
  }
  printf("graspforce %s: ||f|| = %.10f\n", gf_version(), report.force_norm);
  gf_solver_destroy(solver);
  return 0;
}
