/* Smoke test of the C ABI, built by tests/c_api.rs: the report's Example 1 from geometry, and
 * the statuses around it. Prints one line per check; exits 1 on the first failure. */
#include "graspforce.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static int check(int ok, const char *what) {
  printf("%s %s\n", ok ? "ok" : "FAILED", what);
  return ok;
}

int main(void) {
  const double s = sqrt(3.0);
  const GfContact contacts[3] = {
      {{0.5, 1.5 * s, 0}, {-s / 2, -0.5, 0}, {0.5, -s / 2, 0}, 0.3},
      {{-1, 0, 0}, {1, 0, 0}, {0, 1, 0}, 0.3},
      {{0.5, -1.5 * s, 0}, {-s / 2, 0.5, 0}, {0.5, s / 2, 0}, 0.3},
  };
  const double weight[6] = {0, 0, -1, 0, 0, 0};
  double forces[9];
  GfReport report;
  GfSolver *solver = NULL;
  int ok = check(strcmp(gf_version(), GF_VERSION) == 0, "version") &&
           check(gf_version_number() >= GF_VERSION_NUMBER &&
                     gf_version_number() / 10000 == GF_VERSION_MAJOR,
                 "run-time version check") &&
           check(gf_version_number() == GF_VERSION_NUMBER, "version number") &&
           check(gf_solver_create(contacts, 3, NULL, &solver) == GF_OK, "create") &&
           check(gf_solver_forces(solver, forces, 9) == GF_NOT_SOLVED, "forces before solve") &&
           check(gf_solver_set_wrench(solver, weight) == GF_OK, "set_wrench") &&
           check(gf_solver_solve(solver, &report) == GF_OK, "solve") &&
           check(gf_solver_forces(solver, forces, 8) == GF_BUFFER_TOO_SMALL, "small buffer") &&
           check(gf_solver_forces(solver, forces, 9) == GF_OK, "forces") &&
           check(gf_solver_solve(NULL, NULL) == GF_NULL_POINTER, "null handle") &&
           check(strcmp(gf_status_string(77), "unknown status") == 0, "unknown status");
  if (ok) {
    printf("ex1 norm %.10f\n", report.force_norm);
  } else {
    printf("last error: %s\n", gf_solver_last_error(solver));
  }
  gf_solver_destroy(solver);
  return ok ? 0 : 1;
}
