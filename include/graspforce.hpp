/*
 * graspforce.hpp: header-only C++17 RAII wrapper over the C API in graspforce.h.
 *
 * Ownership: graspforce::Solver owns one GfSolver handle and destroys it in its destructor. It is
 * move-only; a moved-from Solver holds no handle, and every call on it throws graspforce::Error
 * with GF_NULL_POINTER (destroying or assigning to it is fine).
 *
 * Errors: usage errors throw, outcomes are returned.
 *  - graspforce::Error (a std::runtime_error carrying the GfStatus and the library's message from
 *    gf_solver_last_error) is thrown for GF_INVALID_ARGUMENT, GF_NULL_POINTER,
 *    GF_BUFFER_TOO_SMALL and GF_INTERNAL_ERROR: bad inputs, wrong buffer sizes, library bugs.
 *  - solve() returns the GfReport whatever the solve's outcome; report.status says GF_OK,
 *    GF_INFEASIBLE, GF_MAX_ITERATIONS, GF_DIVERGED or GF_NUMERICAL_ERROR. forces(out, len)
 *    returns the status of what it read (GF_OK, GF_MAX_ITERATIONS, GF_DIVERGED, GF_NOT_SOLVED).
 *  Why: a wrench the grasp cannot hold is an expected event in a controller, to be handled on the
 *  spot, not unwound; and a real-time loop that passes valid arguments never reaches a throw, so
 *  it never allocates. The convenience forces() returning a std::vector has no other channel and
 *  throws for every status but GF_OK.
 *
 * Eigen: matrices cross as pointer + size, so they map without copies, e.g.
 *     std::vector<double> g = solver.grasp_matrix();   // 6 x num_forces(), column-major
 *     Eigen::Map<const Eigen::Matrix<double, 6, Eigen::Dynamic>> G(g.data(), 6, solver.num_forces());
 *     Eigen::VectorXd f(solver.num_forces());
 *     solver.forces(f.data(), static_cast<std::size_t>(f.size()));
 *
 * Real time: set_wrench(), solve() and forces(out, len) allocate nothing (gf_* guarantees).
 * Threads: as GfSolver, one thread at a time per Solver; distinct Solvers are independent.
 *
 * Batches: Solver::solve_sequence() runs one grasp through many wrenches in one call; a
 * graspforce::Batch (move-only, owning a GfBatch and its thread pool) solves many grasps in
 * parallel, bitwise as one new Solver per grasp would. Both throw only for usage errors: each
 * wrench's or grasp's outcome is its report's (or status array's) value.
 */

#ifndef GRASPFORCE_HPP
#define GRASPFORCE_HPP

#include "graspforce.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace graspforce {

/** A failed call: the GfStatus and the library's message. */
class Error : public std::runtime_error {
 public:
  Error(GfStatus status, const std::string& message) : std::runtime_error(message), status_(status) {}

  GfStatus status() const noexcept { return status_; }

 private:
  GfStatus status_;
};

namespace detail {

[[noreturn]] inline void raise(GfStatus status, const GfSolver* solver) {
  // A NULL handle's failure is recorded in the calling thread's slot, read with NULL as well.
  throw Error(status, gf_solver_last_error(solver));
}

/** Throws for every status but GF_OK. */
inline void require_ok(GfStatus status, const GfSolver* solver) {
  if (status != GF_OK) {
    raise(status, solver);
  }
}

/** Throws for usage errors, returns outcome statuses (see the header comment). */
inline GfStatus outcome(GfStatus status, const GfSolver* solver) {
  switch (status) {
    case GF_INVALID_ARGUMENT:
    case GF_NULL_POINTER:
    case GF_BUFFER_TOO_SMALL:
    case GF_INTERNAL_ERROR:
      raise(status, solver);
    default:
      return status;
  }
}

}  // namespace detail

/** A minimum-force grasp solver for a fixed number of contacts (see GfSolver). */
class Solver {
 public:
  /** Force components of a hard contact: [fn, ft1, ft2]. */
  static constexpr std::size_t kComponents = 3;

  /** A solver for hard contacts given by their geometry; the wrench starts at zero. */
  Solver(const GfContact* contacts, std::size_t num_contacts, const GfOptions& options = gf_options_default())
      : num_contacts_(num_contacts) {
    detail::require_ok(gf_solver_create(contacts, num_contacts, &options, &handle_), nullptr);
    num_forces_ = query_num_forces();
  }

  /** A solver for contacts with one model each (GF_CONTACT_HARD, _SOFT, _FRICTIONLESS). */
  static Solver with_models(const GfContact* contacts, const GfContactModel* models, std::size_t num_contacts,
                            const GfOptions& options = gf_options_default()) {
    GfSolver* handle = nullptr;
    detail::require_ok(gf_solver_create_with_models(contacts, models, num_contacts, &options, &handle), nullptr);
    return Solver(handle, num_contacts);
  }

  static Solver with_models(const std::vector<GfContact>& contacts, const std::vector<GfContactModel>& models,
                            const GfOptions& options = gf_options_default()) {
    if (models.size() != contacts.size()) {
      throw Error(GF_INVALID_ARGUMENT, "invalid argument: one contact model per contact");
    }
    return with_models(contacts.data(), models.data(), contacts.size(), options);
  }

  explicit Solver(const std::vector<GfContact>& contacts, const GfOptions& options = gf_options_default())
      : Solver(contacts.data(), contacts.size(), options) {}

  /** A solver for a raw 6 x 3n column-major grasp matrix and n friction coefficients. */
  static Solver from_grasp_matrix(const double* grasp_matrix, std::size_t num_contacts, const double* friction,
                                  const GfOptions& options = gf_options_default()) {
    GfSolver* handle = nullptr;
    detail::require_ok(gf_solver_create_from_grasp_matrix(grasp_matrix, num_contacts, friction, &options, &handle),
                       nullptr);
    return Solver(handle, num_contacts);
  }

  /** A solver for a raw 6 x num_forces grasp matrix (each contact's columns in its model's
   *  order), n friction coefficients and n models. */
  static Solver from_grasp_matrix_with_models(const double* grasp_matrix, const double* friction,
                                              const GfContactModel* models, std::size_t num_contacts,
                                              const GfOptions& options = gf_options_default()) {
    GfSolver* handle = nullptr;
    detail::require_ok(gf_solver_create_from_grasp_matrix_with_models(grasp_matrix, friction, models, num_contacts,
                                                                      &options, &handle),
                       nullptr);
    return Solver(handle, num_contacts);
  }

  ~Solver() { gf_solver_destroy(handle_); }

  Solver(Solver&& other) noexcept
      : handle_(std::exchange(other.handle_, nullptr)),
        num_contacts_(std::exchange(other.num_contacts_, 0)),
        num_forces_(std::exchange(other.num_forces_, 0)) {}

  Solver& operator=(Solver&& other) noexcept {
    if (this != &other) {
      gf_solver_destroy(handle_);
      handle_ = std::exchange(other.handle_, nullptr);
      num_contacts_ = std::exchange(other.num_contacts_, 0);
      num_forces_ = std::exchange(other.num_forces_, 0);
    }
    return *this;
  }

  Solver(const Solver&) = delete;
  Solver& operator=(const Solver&) = delete;

  std::size_t num_contacts() const noexcept { return num_contacts_; }
  /** Length of the force vector: the contacts' components summed (kComponents * num_contacts()
   *  for hard contacts). */
  std::size_t num_forces() const noexcept { return num_forces_; }
  /** Values of the grasp matrix: 6 * num_forces(). */
  std::size_t grasp_matrix_size() const noexcept { return 6 * num_forces(); }

  /** New geometry, same contact count; keeps the warm start. */
  void set_contacts(const GfContact* contacts, std::size_t num_contacts) {
    detail::require_ok(gf_solver_set_contacts(handle_, contacts, num_contacts), handle_);
  }

  void set_contacts(const std::vector<GfContact>& contacts) { set_contacts(contacts.data(), contacts.size()); }

  /** The external wrench [fx fy fz tx ty tz] to balance: 6 values. */
  void set_wrench(const double* wrench) { detail::require_ok(gf_solver_set_wrench(handle_, wrench), handle_); }

  void set_wrench(const std::array<double, 6>& wrench) { set_wrench(wrench.data()); }

  /** Solves, warm-started; the report's status tells the outcome (throws only for usage errors). */
  GfReport solve() {
    GfReport report{};
    detail::outcome(gf_solver_solve(handle_, &report), handle_);
    return report;
  }

  /** Forgets the warm start: the next solve starts from lambda = 0, as the report does. */
  void reset_warm_start() { detail::require_ok(gf_solver_reset_warm_start(handle_), handle_); }

  /**
   * Writes the held local forces into out[0 .. num_forces()) without allocating and returns
   * their status: GF_OK (optimal), GF_MAX_ITERATIONS / GF_DIVERGED (last iterate), or
   * GF_NOT_SOLVED (nothing written). Throws GF_BUFFER_TOO_SMALL if len < num_forces().
   */
  GfStatus forces(double* out, std::size_t len) const {
    return detail::outcome(gf_solver_forces(handle_, out, len), handle_);
  }

  /** The optimal local forces; throws unless the last solve returned GF_OK. */
  std::vector<double> forces() const {
    std::vector<double> out(num_forces());
    detail::require_ok(gf_solver_forces(handle_, out.data(), out.size()), handle_);
    return out;
  }

  /** Writes the 6 x num_forces() column-major grasp matrix into out (len >= grasp_matrix_size()). */
  void grasp_matrix(double* out, std::size_t len) const {
    detail::require_ok(gf_solver_grasp_matrix(handle_, out, len), handle_);
  }

  std::vector<double> grasp_matrix() const {
    std::vector<double> out(grasp_matrix_size());
    grasp_matrix(out.data(), out.size());
    return out;
  }

  /**
   * Solves for num_wrenches wrenches (6 values each) in order, warm-started, writing each one's
   * forces (num_forces() values, NaN when none are held) and report: gf_solver_solve_sequence.
   * Per-wrench outcomes are the reports' statuses; throws only for usage errors. No allocation.
   */
  void solve_sequence(const double* wrenches, std::size_t num_wrenches, double* out_forces, std::size_t forces_len,
                      GfReport* out_reports, std::size_t reports_len) {
    detail::require_ok(
        gf_solver_solve_sequence(handle_, wrenches, num_wrenches, out_forces, forces_len, out_reports, reports_len),
        handle_);
  }

  // ---- Grasp analysis (docs/design.md §7): none of these changes the warm start, the held
  // solution or the wrench.

  /**
   * Whether forces in the friction sets (normal-force limits ignored) resist every external
   * wrench. When not and `certificate` is not null, it receives a unit external wrench
   * (G f = -w) that no such forces hold.
   */
  bool force_closure(std::array<double, 6>* certificate = nullptr) {
    uint32_t closed = 0;
    double* out = certificate ? certificate->data() : nullptr;
    detail::require_ok(gf_solver_force_closure(handle_, &closed, out, certificate ? 6 : 0), handle_);
    return closed != 0;
  }

  /**
   * The largest s >= 0 such that s * direction can be held with the friction model and the
   * normal-force limits, into *scale (INFINITY when unbounded). Returns GF_OK, or GF_INFEASIBLE
   * when no s >= 0 can (*scale untouched); throws for usage errors.
   */
  GfStatus max_wrench(const std::array<double, 6>& direction, double* scale) {
    return detail::outcome(gf_solver_max_wrench(handle_, direction.data(), scale), handle_);
  }

  /** The smallest factor k >= 0 (an infimum) on every friction coefficient that makes the grasp
   * force closure; INFINITY when none does. */
  double min_friction() {
    double k = 0.0;
    detail::require_ok(gf_solver_min_friction(handle_, &k), handle_);
    return k;
  }

  /** Ferrari-Canny epsilon bounds {lower, upper} for GF_QUALITY_L1 or GF_QUALITY_LINF, torques
   * divided by torque_scale (a length > 0); {0, 0} when the grasp is not force closure. */
  std::array<double, 2> epsilon_quality(uint32_t norm, double torque_scale) {
    std::array<double, 2> bounds{};
    detail::require_ok(gf_solver_epsilon_quality(handle_, norm, torque_scale, &bounds[0], &bounds[1]), handle_);
    return bounds;
  }

  /** The C handle, for the functions this wrapper does not cover; still owned by this Solver. */
  GfSolver* handle() noexcept { return handle_; }
  const GfSolver* handle() const noexcept { return handle_; }

 private:
  Solver(GfSolver* handle, std::size_t num_contacts) : handle_(handle), num_contacts_(num_contacts) {
    num_forces_ = query_num_forces();
  }

  std::size_t query_num_forces() const {
    std::size_t n = 0;
    detail::require_ok(gf_solver_num_forces(handle_, &n), handle_);
    return n;
  }

  GfSolver* handle_ = nullptr;
  std::size_t num_contacts_ = 0;
  std::size_t num_forces_ = 0;
};

/**
 * What Batch::solve returns for every grasp: forces (each contact's components, 3 per contact
 * for hard contacts), reports, statuses; from Batch::solve_with_models also force_offsets.
 */
struct BatchResult {
  std::vector<double> forces;
  std::vector<GfReport> reports;
  /** GfStatus values: GF_OK, a solve's outcome, or GF_INVALID_ARGUMENT for refused inputs. */
  std::vector<std::uint32_t> statuses;
  /**
   * Batch::solve_with_models: num_grasps + 1 entries (gf_batch_force_offsets), grasp g's forces
   * are forces[force_offsets[g] .. force_offsets[g + 1]). Empty from Batch::solve (3 offsets[g]).
   */
  std::vector<std::size_t> force_offsets;
};

/**
 * Many grasps solved in parallel on a thread pool the batch owns (see GfBatch): move-only, like
 * Solver; a moved-from Batch throws GF_NULL_POINTER. Usage errors throw graspforce::Error with
 * the batch's message; each grasp's outcome is its status, not an exception.
 */
class Batch {
 public:
  /** A pool of num_threads threads (0: rayon's default) solving with `options`. */
  explicit Batch(std::size_t num_threads = 0, const GfOptions& options = gf_options_default()) {
    check(gf_batch_create(num_threads, &options, &handle_), nullptr);
  }

  ~Batch() { gf_batch_destroy(handle_); }

  Batch(Batch&& other) noexcept : handle_(std::exchange(other.handle_, nullptr)) {}

  Batch& operator=(Batch&& other) noexcept {
    if (this != &other) {
      gf_batch_destroy(handle_);
      handle_ = std::exchange(other.handle_, nullptr);
    }
    return *this;
  }

  Batch(const Batch&) = delete;
  Batch& operator=(const Batch&) = delete;

  std::size_t num_threads() const {
    std::size_t n = 0;
    check(gf_batch_num_threads(handle_, &n), handle_);
    return n;
  }

  /** gf_batch_solve into caller-owned buffers (no allocation by the wrapper). */
  void solve(const GfContact* contacts, std::size_t num_contacts, const std::size_t* offsets, std::size_t num_grasps,
             const double* wrenches, double* out_forces, std::size_t forces_len, GfReport* out_reports,
             std::size_t reports_len, std::uint32_t* out_statuses, std::size_t statuses_len) {
    check(gf_batch_solve(handle_, contacts, num_contacts, offsets, num_grasps, wrenches, out_forces, forces_len,
                         out_reports, reports_len, out_statuses, statuses_len),
          handle_);
  }

  /**
   * Grasp g is contacts[offsets[g] .. offsets[g + 1]) under wrenches[g]; offsets has one entry
   * more than wrenches. Throws GF_INVALID_ARGUMENT when they disagree (before any C call).
   */
  BatchResult solve(const std::vector<GfContact>& contacts, const std::vector<std::size_t>& offsets,
                    const std::vector<std::array<double, 6>>& wrenches) {
    if (offsets.size() != wrenches.size() + 1) {
      throw Error(GF_INVALID_ARGUMENT, "invalid argument: offsets must hold one entry more than wrenches");
    }
    BatchResult r{std::vector<double>(3 * contacts.size()), std::vector<GfReport>(wrenches.size()),
                  std::vector<std::uint32_t>(wrenches.size())};
    if (wrenches.empty() && contacts.empty() && offsets[0] == 0) {
      return r;  // no grasp (empty vectors may hold no buffer to pass)
    }
    static_assert(sizeof(std::array<double, 6>) == 6 * sizeof(double), "wrenches are 6 packed doubles");
    solve(contacts.data(), contacts.size(), offsets.data(), wrenches.size(),
          reinterpret_cast<const double*>(wrenches.data()),
          r.forces.data(), r.forces.size(), r.reports.data(), r.reports.size(), r.statuses.data(),
          r.statuses.size());
    return r;
  }

  /** gf_batch_solve_with_models into caller-owned buffers (no allocation by the wrapper). */
  void solve_with_models(const GfContact* contacts, const GfContactModel* models, std::size_t num_contacts,
                         const std::size_t* offsets, std::size_t num_grasps, const double* wrenches,
                         double* out_forces, std::size_t forces_len, GfReport* out_reports, std::size_t reports_len,
                         std::uint32_t* out_statuses, std::size_t statuses_len) {
    check(gf_batch_solve_with_models(handle_, contacts, models, num_contacts, offsets, num_grasps, wrenches,
                                     out_forces, forces_len, out_reports, reports_len, out_statuses, statuses_len),
          handle_);
  }

  /**
   * gf_batch_force_offsets: where each grasp's forces start in solve_with_models' output
   * (num_grasps + 1 entries, the last the forces' length). Throws on refused arguments.
   */
  static std::vector<std::size_t> force_offsets(const std::vector<GfContactModel>& models,
                                                const std::vector<std::size_t>& offsets) {
    if (offsets.empty()) {
      throw Error(GF_INVALID_ARGUMENT, "invalid argument: offsets must hold num_grasps + 1 >= 1 entries");
    }
    std::vector<std::size_t> starts(offsets.size());
    // gf_batch_force_offsets refuses NULL: an empty vector passes a dummy (never read).
    const GfContactModel none{GF_CONTACT_HARD, 0.0};
    check(gf_batch_force_offsets(models.empty() ? &none : models.data(), models.size(), offsets.data(),
                                 offsets.size() - 1, starts.data(), starts.size()),
          nullptr);
    return starts;
  }

  /**
   * Batch::solve with one model per contact (models.size() == contacts.size(), else
   * GF_INVALID_ARGUMENT before any C call); the result's force_offsets say where each grasp's
   * forces are.
   */
  BatchResult solve_with_models(const std::vector<GfContact>& contacts, const std::vector<GfContactModel>& models,
                                const std::vector<std::size_t>& offsets,
                                const std::vector<std::array<double, 6>>& wrenches) {
    if (offsets.size() != wrenches.size() + 1 || models.size() != contacts.size()) {
      throw Error(GF_INVALID_ARGUMENT,
                  "invalid argument: offsets must hold one entry more than wrenches, models one per contact");
    }
    std::vector<std::size_t> starts = force_offsets(models, offsets);
    BatchResult r{std::vector<double>(starts.back()), std::vector<GfReport>(wrenches.size()),
                  std::vector<std::uint32_t>(wrenches.size()), std::move(starts)};
    if (wrenches.empty()) {
      return r;  // no grasp (force_offsets checked that there is no contact either)
    }
    solve_with_models(contacts.data(), models.data(), contacts.size(), offsets.data(), wrenches.size(),
                      reinterpret_cast<const double*>(wrenches.data()), r.forces.data(), r.forces.size(),
                      r.reports.data(), r.reports.size(), r.statuses.data(), r.statuses.size());
    return r;
  }

  /** The message of the last failure (or of the last solve's first failed grasp). */
  std::string last_error() const { return gf_batch_last_error(handle_); }

  /** The C handle; still owned by this Batch. */
  GfBatch* handle() noexcept { return handle_; }

 private:
  /** Throws for every status but GF_OK, with the batch's message (the thread's for NULL). */
  static void check(GfStatus status, const GfBatch* batch) {
    if (status != GF_OK) {
      throw Error(status, gf_batch_last_error(batch));
    }
  }

  GfBatch* handle_ = nullptr;
};

}  // namespace graspforce

#endif /* GRASPFORCE_HPP */
