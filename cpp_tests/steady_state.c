/* A control loop through the C API, for valgrind's heap summary: creation allocates, the loop
 * (set_wrench + solve + forces) must not. Run with the number of ticks as argument; the heap
 * summary's allocation count must not depend on it. */
#include <graspforce.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

int main(int argc, char **argv) {
    const long ticks = argc > 1 ? strtol(argv[1], NULL, 10) : 100;
    const double s3 = sqrt(3.0);
    const GfContact contacts[3] = {
        {{0.5, 1.5 * s3, 0.0}, {-s3 / 2.0, -0.5, 0.0}, {0.5, -s3 / 2.0, 0.0}, 0.3},
        {{-1.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, 0.3},
        {{0.5, -1.5 * s3, 0.0}, {-s3 / 2.0, 0.5, 0.0}, {0.5, s3 / 2.0, 0.0}, 0.3},
    };
    GfSolver *solver = NULL;
    if (gf_solver_create(contacts, 3, NULL, &solver) != GF_OK) {
        fprintf(stderr, "%s\n", gf_solver_last_error(NULL));
        return 1;
    }
    double forces[9];
    int failures = 0;
    for (long k = 0; k < ticks; ++k) {
        const double a = 2.0 * 3.141592653589793 * (double)(k % 100) / 100.0;
        const double wrench[6] = {cos(a), sin(a), -0.5, 0.0, 0.0, 0.0};
        failures += gf_solver_set_wrench(solver, wrench) != GF_OK;
        failures += gf_solver_solve(solver, NULL) != GF_OK;
        failures += gf_solver_forces(solver, forces, 9) != GF_OK;
    }
    gf_solver_destroy(solver);
    return failures == 0 ? 0 : 1;
}
