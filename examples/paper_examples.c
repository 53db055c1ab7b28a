/*
 * The paper's three examples ("Grasping force optimization using dual methods", section 4)
 * through the C API, the paper's printed numbers beside ours for both methods:
 *   - the paper's dual gradient (method 1, alpha = 0.7, eps = 1e-4), which reproduces them;
 *   - the exact dual active-set method (method 0, the default), the true optimum of the same
 *     pyramid problem (slightly above the paper's norms: the paper stops early).
 * The grasp is built from the paper's grasp matrix, so contact 3 keeps the paper's left-handed
 * frame and the forces compare component by component.
 *
 * Exits 1 if any number strays from the report (or the exact optimum) beyond the documented
 * agreement, so it doubles as a test.
 */
#include "graspforce.h"

#include <math.h>
#include <stdio.h>

#define NUM_CONTACTS 3
#define NUM_FORCES (3 * NUM_CONTACTS)
#define STEPS 100 /* samples of Example 3's rotation */

/* The paper's dual gradient agrees with its printed forces to this (docs/design.md section 2). */
#define PRINTED_AGREEMENT 1.5e-3
/* The exact optima of docs/design.md section 2 are given to 10 decimals. */
#define OPTIMUM_AGREEMENT 1e-9

struct example {
  const char *name;
  double wrench[6];
  double printed_forces[NUM_FORCES];
  double printed_norm;
  unsigned printed_iterations;
  double optimum; /* exact optimum of the pyramid problem (docs/design.md section 2) */
};

static const struct example EXAMPLES[2] = {
    {"Example 1: the weight, w = (0, 0, -1, 0, 0, 0)",
     {0, 0, -1, 0, 0, 0},
     {1.1108, 0.0891, 0.3333, 1.8348, 0.0, 0.3333, 1.1108, 0.0891, 0.3333},
     2.4867,
     730,
     2.4872326232},
    {"Example 2: w = (1, -2, 5, -4, 1, 2)",
     {1, -2, 5, -4, 1, 2},
     {4.1229, -1.1030, -0.5635, 8.9113, -0.8877, -2.3333, 7.0107, 0.5643, -2.1031},
     12.5725,
     888,
     12.5732000947},
};

/* Table 1 of the report: rotation step (of 100), printed forces, printed norm. */
struct table_row {
  int step;
  const char *angle;
  double forces[NUM_FORCES];
  double norm;
};

static const struct table_row TABLE1[4] = {
    {0, "0", {0.4918, -0.1476, 0, -0.0001, 0.0000, 0, 0.4921, -0.1476, 0}, 0.7265},
    {25, "pi/2", {0.9763, 0.2930, 0, 1.4582, -0.4375, 0, 0.7472, -0.2242, 0}, 1.9913},
    {50, "pi", {-0.0001, 0.0000, 0, 0.9999, 0.0000, 0, -0.0001, 0.0000, 0}, 0.9999},
    {75, "3pi/2", {0.7471, -0.2242, 0, 1.4582, 0.4375, 0, 0.9763, 0.2930, 0}, 1.9913},
};
static const double EX3_OPTIMUM_AT_0 = 0.7265971404;
static const double EX3_PRINTED_MEAN = 216, EX3_PRINTED_MAX = 2545;

static int mismatches = 0;

static void expect(int ok, const char *what, double got, double want) {
  if (!ok) {
    printf("MISMATCH: %s: %.10g, expected %.10g\n", what, got, want);
    ++mismatches;
  }
}

static double max_abs_diff(const double *a, const double *b, int len) {
  double worst = 0.0;
  for (int k = 0; k < len; ++k) {
    worst = fmax(worst, fabs(a[k] - b[k]));
  }
  return worst;
}

/* The paper's grasp matrix, exact entries (docs/design.md section 2), column-major 6 x 9. */
static void report_grasp_matrix(double g[6 * NUM_FORCES]) {
  const double s = sqrt(3.0);
  const double rows[6][NUM_FORCES] = {
      {-s / 2, 0.5, 0, 1, 0, 0, -s / 2, 0.5, 0},
      {-0.5, -s / 2, 0, 0, 1, 0, 0.5, s / 2, 0},
      {0, 0, 1, 0, 0, 1, 0, 0, 1},
      {0, 0, 1.5 * s, 0, 0, 0, 0, 0, -1.5 * s},
      {0, 0, -0.5, 0, 0, 1, 0, 0, -0.5},
      {2, -s, 0, 0, -1, 0, -2, s, 0},
  };
  for (int c = 0; c < NUM_FORCES; ++c) {
    for (int r = 0; r < 6; ++r) {
      g[r + 6 * c] = rows[r][c];
    }
  }
}

/* A solver of the paper's grasp: method 1 with the paper's alpha and eps, or method 0. */
static GfSolver *create_solver(uint32_t method) {
  double g[6 * NUM_FORCES];
  const double friction[NUM_CONTACTS] = {0.3, 0.3, 0.3};
  GfOptions options = gf_options_default();
  options.method = method;
  if (method == GF_METHOD_DUAL_GRADIENT) {
    options.step_size = 0.7;
    options.tolerance = 1e-4;
  }
  report_grasp_matrix(g);
  GfSolver *solver = NULL;
  if (gf_solver_create_from_grasp_matrix(g, NUM_CONTACTS, friction, &options, &solver) != GF_OK) {
    printf("cannot create the solver: %s\n", gf_solver_last_error(NULL));
  }
  return solver;
}

struct run {
  GfReport report;
  double forces[NUM_FORCES];
};

/* Sets the wrench, solves (warm-started from the handle's previous solve), reads the forces. */
static int solve(GfSolver *solver, const double wrench[6], struct run *out) {
  if (gf_solver_set_wrench(solver, wrench) != GF_OK || gf_solver_solve(solver, &out->report) != GF_OK ||
      gf_solver_forces(solver, out->forces, NUM_FORCES) != GF_OK) {
    printf("solve failed: %s\n", gf_solver_last_error(solver));
    ++mismatches;
    return 0;
  }
  return 1;
}

#define ROW "  %-22s "

static void print_forces(const struct example *ex, const struct run *gradient, const struct run *exact) {
  static const char *const COMPONENT[3] = {"fn", "ft1", "ft2"};
  for (int k = 0; k < NUM_FORCES; ++k) {
    char label[24];
    snprintf(label, sizeof label, "f%d %s", k / 3 + 1, COMPONENT[k % 3]);
    printf(ROW "%10.4f %16.4f %16.10f\n", label, ex->printed_forces[k], gradient->forces[k], exact->forces[k]);
  }
}

static void print_figures(const struct run *gradient, const struct run *exact) {
  const GfReport *g = &gradient->report, *e = &exact->report;
  printf(ROW "%10s %16.2e %16.2e\n", "||G f + w||", "", g->equilibrium_residual, e->equilibrium_residual);
  printf(ROW "%10s %16.2e %16.2e\n", "pyramid violation", "", g->model_violation, e->model_violation);
  printf(ROW "%10s %16.2e %16.2e\n", "Coulomb cone violation", "", g->cone_violation, e->cone_violation);
  printf(ROW "%10s %16.2e %16.2e\n", "KKT residual", "", g->kkt_residual, e->kkt_residual);
}

/* What the exact solver says of the paper's printed forces. */
static void judge_printed(GfSolver *exact, const struct example *ex, double optimum) {
  GfEvaluation e;
  if (gf_solver_evaluate(exact, ex->printed_forces, NUM_FORCES, &e) != GF_OK) {
    printf("evaluate failed: %s\n", gf_solver_last_error(exact));
    ++mismatches;
    return;
  }
  printf("  the paper's printed forces: ||f|| = %.6f, %.1e below the optimum, outside the pyramid by %.1e\n",
         e.force_norm, optimum - e.force_norm, e.model_violation);
  expect(e.model_violation > 0.0, "the printed forces leave the pyramid (the paper stops early)",
         e.model_violation, 0.0);
}

static void run_example(const struct example *ex, GfSolver *gradient_solver, GfSolver *exact_solver) {
  struct run gradient, exact;
  if (!solve(gradient_solver, ex->wrench, &gradient) || !solve(exact_solver, ex->wrench, &exact)) {
    return;
  }
  printf("\n%s\n", ex->name);
  printf(ROW "%10s %16s %16s\n", "", "report", "dual gradient", "exact");
  printf(ROW "%10u %16u %16u\n", "iterations", ex->printed_iterations, gradient.report.iterations,
         exact.report.iterations);
  printf(ROW "%10.4f %16.6f %16.10f\n", "||f||", ex->printed_norm, gradient.report.force_norm,
         exact.report.force_norm);
  print_forces(ex, &gradient, &exact);
  print_figures(&gradient, &exact);
  judge_printed(exact_solver, ex, exact.report.force_norm);

  expect(max_abs_diff(gradient.forces, ex->printed_forces, NUM_FORCES) <= PRINTED_AGREEMENT,
         "dual gradient forces vs the paper's", max_abs_diff(gradient.forces, ex->printed_forces, NUM_FORCES), 0.0);
  expect(fabs(gradient.report.force_norm - ex->printed_norm) <= PRINTED_AGREEMENT, "dual gradient ||f||",
         gradient.report.force_norm, ex->printed_norm);
  expect(fabs(exact.report.force_norm - ex->optimum) <= OPTIMUM_AGREEMENT, "exact ||f||", exact.report.force_norm,
         ex->optimum);
}

/* One solve per rotation step, warm-started, as the report does; fills the norms and forces. */
static int rotate(GfSolver *solver, struct run runs[STEPS]) {
  const double pi = acos(-1.0);
  for (int k = 0; k < STEPS; ++k) {
    const double a = 2.0 * pi * k / STEPS;
    const double w[6] = {cos(a), sin(a), 0, 0, 0, 0};
    if (!solve(solver, w, &runs[k])) {
      return 0;
    }
  }
  return 1;
}

static void iteration_stats(const struct run runs[STEPS], double *mean, unsigned *max) {
  unsigned long total = 0;
  *max = 0;
  for (int k = 0; k < STEPS; ++k) {
    total += runs[k].report.iterations;
    *max = runs[k].report.iterations > *max ? runs[k].report.iterations : *max;
  }
  *mean = (double)total / STEPS;
}

static void run_rotation(GfSolver *gradient_solver, GfSolver *exact_solver) {
  static struct run gradient[STEPS], exact[STEPS];
  if (!rotate(gradient_solver, gradient) || !rotate(exact_solver, exact)) {
    return;
  }
  double gradient_mean, exact_mean;
  unsigned gradient_max, exact_max;
  iteration_stats(gradient, &gradient_mean, &gradient_max);
  iteration_stats(exact, &exact_mean, &exact_max);
  printf("\nExample 3: w = (cos a, sin a, 0, 0, 0, 0), %d steps of one turn, warm started\n", STEPS);
  printf(ROW "%10s %16s %16s\n", "", "report", "dual gradient", "exact");
  printf(ROW "%10.0f %16.1f %16.2f\n", "mean iterations", EX3_PRINTED_MEAN, gradient_mean, exact_mean);
  printf(ROW "%10.0f %16u %16u\n", "max iterations", EX3_PRINTED_MAX, gradient_max, exact_max);
  for (int r = 0; r < 4; ++r) {
    const struct table_row *row = &TABLE1[r];
    const struct run *g = &gradient[row->step], *e = &exact[row->step];
    char label[32];
    snprintf(label, sizeof label, "||f|| at a = %s", row->angle);
    printf(ROW "%10.4f %16.6f %16.10f\n", label, row->norm, g->report.force_norm, e->report.force_norm);
    expect(max_abs_diff(g->forces, row->forces, NUM_FORCES) <= PRINTED_AGREEMENT, "Table 1, dual gradient forces",
           max_abs_diff(g->forces, row->forces, NUM_FORCES), 0.0);
    expect(max_abs_diff(e->forces, row->forces, NUM_FORCES) <= PRINTED_AGREEMENT, "Table 1, exact forces",
           max_abs_diff(e->forces, row->forces, NUM_FORCES), 0.0);
  }
  expect(fabs(exact[0].report.force_norm - EX3_OPTIMUM_AT_0) <= OPTIMUM_AGREEMENT, "Example 3 exact ||f|| at a = 0",
         exact[0].report.force_norm, EX3_OPTIMUM_AT_0);
}

int main(void) {
  printf("graspforce %s: the paper's examples (mu = 0.3, m = 12, outer pyramid)\n", gf_version());
  printf("dual gradient: the paper's method, alpha = 0.7, eps = 1e-4; exact: dual active set\n");
  for (int k = 0; k < 2; ++k) {
    /* Fresh solvers per example: the report starts each one from lambda = 0. */
    GfSolver *gradient = create_solver(GF_METHOD_DUAL_GRADIENT);
    GfSolver *exact = create_solver(GF_METHOD_EXACT);
    if (gradient && exact) {
      run_example(&EXAMPLES[k], gradient, exact);
    } else {
      ++mismatches;
    }
    gf_solver_destroy(gradient);
    gf_solver_destroy(exact);
  }
  GfSolver *gradient = create_solver(GF_METHOD_DUAL_GRADIENT);
  GfSolver *exact = create_solver(GF_METHOD_EXACT);
  if (gradient && exact) {
    run_rotation(gradient, exact);
  } else {
    ++mismatches;
  }
  gf_solver_destroy(gradient);
  gf_solver_destroy(exact);
  if (mismatches) {
    printf("\n%d mismatch(es) with the report\n", mismatches);
    return 1;
  }
  printf("\nall numbers agree with the report (dual gradient) and with the exact optima (exact)\n");
  return 0;
}
