/* The batch functions from C, built by tests/c_api.rs: a batch of four grasps (the report's three
 * contacts under two wrenches, two opposed fingers, and a grasp with a zero normal) on two threads
 * against one new handle per grasp, and a sequence of wrenches against a loop of single solves:
 * bit for bit; then the same batch with soft fingers (gf_batch_solve_with_models), whose two
 * fingers now hold the twist with the closed-form forces. Prints one line per check; exits 1 on
 * the first failure. */
#include "graspforce.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static int check(int ok, const char *what) {
  printf("%s %s\n", ok ? "ok" : "FAILED", what);
  return ok;
}

/* Bitwise equality of two reports, field by field (the struct has padding): the five doubles
   from force_norm to kkt_residual as bytes. */
static int same_report(const GfReport *a, const GfReport *b) {
  return a->status == b->status && a->iterations == b->iterations &&
         memcmp(&a->force_norm, &b->force_norm, 5 * sizeof(double)) == 0 &&
         a->active_constraints == b->active_constraints;
}

/* What a caller solving one wrench writes: the held forces, NaN when none are held. */
static void held_forces(const GfSolver *solver, double *out, size_t len) {
  GfStatus s = gf_solver_forces(solver, out, len);
  if (s != GF_OK && s != GF_MAX_ITERATIONS && s != GF_DIVERGED) {
    for (size_t k = 0; k < len; ++k) out[k] = NAN;
  }
}

int main(void) {
  const double s3 = sqrt(3.0);
  const GfContact contacts[11] = {
      {{0.5, 1.5 * s3, 0}, {-s3 / 2, -0.5, 0}, {0.5, -s3 / 2, 0}, 0.3},
      {{-1, 0, 0}, {1, 0, 0}, {0, 1, 0}, 0.3},
      {{0.5, -1.5 * s3, 0}, {-s3 / 2, 0.5, 0}, {0.5, s3 / 2, 0}, 0.3},
      {{0.5, 1.5 * s3, 0}, {-s3 / 2, -0.5, 0}, {0.5, -s3 / 2, 0}, 0.3},
      {{-1, 0, 0}, {1, 0, 0}, {0, 1, 0}, 0.3},
      {{0.5, -1.5 * s3, 0}, {-s3 / 2, 0.5, 0}, {0.5, s3 / 2, 0}, 0.3},
      {{0, 0.05, 0}, {0, -1, 0}, {0, 0, 0}, 0.5},
      {{0, -0.05, 0}, {0, 1, 0}, {0, 0, 0}, 0.5},
      {{0, 0.05, 0}, {0, -1, 0}, {0, 0, 0}, 0.5},
      {{0, -0.05, 0}, {0, 0, 0}, {0, 0, 0}, 0.5},
      {{0.05, 0, 0}, {-1, 0, 0}, {0, 0, 0}, 0.5},
  };
  const size_t offsets[5] = {0, 3, 6, 8, 11};
  /* Grasp 2: a torque about the line through the two fingers, which no forces of theirs make. */
  const double wrenches[24] = {0, 0, -1, 0, 0, 0, 1, -2, 5, -4, 1, 2,
                               0, 0, 0, 0, 1, 0, 0, 0, -1, 0, 0, 0};
  double forces[33], alone[9];
  GfReport reports[4], report;
  uint32_t statuses[4];
  GfBatch *batch = NULL;
  size_t threads = 0;
  int ok = check(gf_batch_create(2, NULL, &batch) == GF_OK, "batch create") &&
           check(gf_batch_num_threads(batch, &threads) == GF_OK && threads == 2, "two threads") &&
           check(gf_batch_solve(batch, contacts, 11, offsets, 4, wrenches, forces, 33, reports, 4,
                                statuses, 4) == GF_OK,
                 "batch solve") &&
           check(statuses[0] == GF_OK && statuses[1] == GF_OK && statuses[2] == GF_INFEASIBLE &&
                     statuses[3] == GF_INVALID_ARGUMENT,
                 "statuses: optimal, optimal, infeasible (two fingers), refused (zero normal)") &&
           check(strncmp(gf_batch_last_error(batch), "grasp 2: infeasible", 19) == 0,
                 "the first failure's message");
  for (size_t g = 0; ok && g < 4; ++g) {
    size_t n = offsets[g + 1] - offsets[g];
    GfSolver *solver = NULL;
    GfStatus created = gf_solver_create(contacts + offsets[g], n, NULL, &solver);
    if (created == GF_OK) {
      gf_solver_set_wrench(solver, wrenches + 6 * g);
      gf_solver_solve(solver, &report);
      held_forces(solver, alone, 3 * n);
    } else {
      report = (GfReport){GF_NOT_SOLVED, 0, 0, 0, 0, 0, 0, 0};
      for (size_t k = 0; k < 3 * n; ++k) alone[k] = NAN;
    }
    gf_solver_destroy(solver);
    ok = check(same_report(&report, &reports[g]) &&
                   memcmp(alone, forces + 3 * offsets[g], 3 * n * sizeof(double)) == 0,
               "grasp equal to a new handle's solve, bit for bit");
  }
  gf_batch_destroy(batch);

  /* Soft fingers (gamma = 0.01) on grasp 2, the exact cone: the twist T = 1 about the fingers'
     axis is held with fn = T / (2 gamma) = 50 and |tau| = T / 2 on each finger. */
  GfContactModel models[11];
  for (size_t i = 0; i < 11; ++i) models[i] = (GfContactModel){GF_CONTACT_HARD, 0};
  models[6] = models[7] = (GfContactModel){GF_CONTACT_SOFT, 0.01};
  size_t starts[5];
  const size_t expected_starts[5] = {0, 9, 18, 26, 35};
  double mixed[35], pinch[8];
  GfOptions cone = gf_options_default();
  cone.friction_model = GF_FRICTION_MODEL_EXACT_CONE;
  GfSolver *soft = NULL;
  ok = ok &&
       check(gf_batch_force_offsets(models, 11, offsets, 4, starts, 5) == GF_OK &&
                 memcmp(starts, expected_starts, sizeof starts) == 0,
             "force offsets 0 9 18 26 35") &&
       check(gf_batch_create(2, &cone, &batch) == GF_OK &&
                 gf_batch_solve_with_models(batch, contacts, models, 11, offsets, 4, wrenches, mixed,
                                            35, reports, 4, statuses, 4) == GF_OK,
             "batch solve with models") &&
       check(statuses[2] == GF_OK && fabs(mixed[18] - 50) <= 1e-9 * 50 && fabs(mixed[22] - 50) <= 1e-9 * 50 &&
                 fabs(fabs(mixed[21]) - 0.5) <= 1e-9 && fabs(fabs(mixed[25]) - 0.5) <= 1e-9,
             "soft fingers hold the twist: fn = 50, |tau| = 0.5") &&
       check(gf_solver_create_with_models(contacts + 6, models + 6, 2, &cone, &soft) == GF_OK &&
                 gf_solver_set_wrench(soft, wrenches + 12) == GF_OK &&
                 gf_solver_solve(soft, &report) == GF_OK &&
                 gf_solver_forces(soft, pinch, 8) == GF_OK && same_report(&report, &reports[2]) &&
                 memcmp(pinch, mixed + 18, sizeof pinch) == 0,
             "the soft grasp equal to a new handle's solve, bit for bit");
  gf_solver_destroy(soft);
  gf_batch_destroy(batch);

  /* Example 3's rotation, 100 steps, with a heavy wrench at step 50 (infeasible under the limit). */
  GfOptions options = gf_options_default();
  options.max_normal_force = 10;
  double trajectory[600], sequence_forces[900];
  GfReport sequence_reports[100];
  for (int k = 0; k < 100; ++k) {
    double a = 2 * 3.14159265358979323846 * k / 100, m = k == 50 ? 1e3 : 1;
    const double w[6] = {m * cos(a), m * sin(a), 0, 0, 0, 0};
    memcpy(trajectory + 6 * k, w, sizeof w);
  }
  GfSolver *seq = NULL, *loop = NULL;
  ok = ok && check(gf_solver_create(contacts, 3, &options, &seq) == GF_OK &&
                       gf_solver_create(contacts, 3, &options, &loop) == GF_OK,
                   "solvers") &&
       check(gf_solver_solve_sequence(seq, trajectory, 100, sequence_forces, 900, sequence_reports,
                                      100) == GF_OK,
             "solve_sequence") &&
       check(sequence_reports[50].status == GF_INFEASIBLE &&
                 strncmp(gf_solver_last_error(seq), "wrench 50: infeasible", 21) == 0,
             "the heavy wrench is infeasible and named");
  for (int k = 0; ok && k < 100; ++k) {
    gf_solver_set_wrench(loop, trajectory + 6 * k);
    if (gf_solver_solve(loop, &report) != GF_OK) gf_solver_reset_warm_start(loop);
    held_forces(loop, alone, 9);
    ok = same_report(&report, &sequence_reports[k]) &&
         memcmp(alone, sequence_forces + 9 * k, sizeof alone) == 0;
    if (!ok) printf("wrench %d differs\n", k);
  }
  ok = ok && check(1, "sequence equal to the loop, bit for bit");
  if (ok) printf("batch and sequence equal\n");
  gf_solver_destroy(seq);
  gf_solver_destroy(loop);
  return ok ? 0 : 1;
}
