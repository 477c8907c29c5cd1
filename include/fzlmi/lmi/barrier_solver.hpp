#pragma once
/// @file
/// BarrierSolver: a log-det barrier interior-point method for block-diagonal LMIs in
/// SDPA form (sdp_problem.hpp), built for problems with few shared variables and very
/// many small blocks. Method and references: docs/lmi-solver.md.
///
/// - kMinimiseObjective, kMaximiseMargin: an infeasible-start primal-dual
///   path-following method on the SDPA pair
///     (P) minimise c^T x  s.t. Z = sum_i x_i F_i - F_0 >= 0,
///     (D) maximise <F_0, Y> s.t. <F_i, Y> = c_i, Y >= 0,
///   with the HKM search direction and Mehrotra's predictor-corrector
///   (Helmberg-Rendl-Vanderbei-Wolkowicz 1996; Kojima-Shindoh-Hara 1997; Monteiro 1997;
///   Borchers 1999 (CSDP); Todd-Toh-Tutuncu 1998). Ends with an optimal pair, a Farkas
///   certificate Y (primal infeasible), a primal ray (unbounded), or "marginal" when the
///   margin t* of a margin problem is within tolerance of zero. On problems with many
///   blocks the same method runs inside a block-generation loop (a cutting-plane /
///   constraint-generation method: solve over a subset of the blocks, add the blocks the
///   answer violates, repeat), whose answer is the whole problem's; see the Options.
/// - kAnalyticCentre, kMaxDet: a barrier method with damped Newton steps from a strictly
///   feasible point found by a phase-I margin problem (Vandenberghe-Boyd-Wu 1998).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "fzlmi/lmi/sdp_problem.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::lmi {

/// What Solve() computes.
enum class SolveMode {
  kMinimiseObjective,  ///< minimise c^T x
  kMaximiseMargin,     ///< c must be -e_t for one variable t: maximise t, report t*
  kAnalyticCentre,     ///< maximise sum_blocks log det F_b(x) (c ignored); set must be bounded
  kMaxDet,             ///< minimise c^T x - sum_{b in logdet_blocks} log det F_b(x), F(x) >= 0
};

/// How the Newton (Schur complement) system is factorised.
enum class SchurMethod {
  kAuto,    ///< dense unless the Schur matrix is large and sparse (see Options)
  kDense,   ///< Eigen's LLT (LDLT as fallback)
  kSparse,  ///< SuiteSparse CHOLMOD (supernodal/simplicial, AMD ordering)
};

/// How each block keeps its coefficient matrices F_i (and so how its part of the Schur
/// complement is assembled).
enum class CoefficientStorage {
  /// Sparse for a non-diagonal block of size >= 24 whose coefficients have at most 2 % of
  /// their lower triangles nonzero; dense otherwise (every SPEC family, SDPLIB's control,
  /// hinf and truss problems).
  kAuto,
  kDense,   ///< every block dense: b^2 numbers per coefficient, Schur part from H_j = LZ^-1 F_j LY
  /// Every non-diagonal block as lists of entries: memory by the nonzeros, Schur part by
  /// the sparse formulas of Fujisawa-Kojima-Nakata (docs/lmi-solver.md).
  kSparse,
};

enum class SolverStatus {
  kOptimal,           ///< gap and residuals within tolerance
  kMarginal,          ///< margin mode: |t*| <= margin_tolerance (feasible but not strictly)
  kInfeasible,        ///< primal infeasible: dual contains a Farkas certificate Y
  kUnbounded,         ///< dual infeasible: x is a primal ray (c^T x = -1, sum x_i F_i >= 0)
  kIterationLimit,    ///< max_iterations reached first
  kNumericalFailure,  ///< the iteration stalled or a factorisation broke down
  /// The iteration stalled or a factorisation broke down, but the best iterate meets the
  /// reduced tolerances (inaccurate_gap_tolerance, inaccurate_feasibility_tolerance): an
  /// answer to about six digits, not optimal at the asked accuracy (OSQP's "solved
  /// inaccurate", CSDP's "partial success").
  kOptimalInaccurate,
};

const char* ToString(SolverStatus s);
const char* ToString(CoefficientStorage s);
const char* ToString(SolveMode m);

struct BarrierSolverOptions {
  /// Interior-point iterations (predictor-corrector pairs, or Newton steps) allowed.
  int max_iterations = 100;
  /// Relative duality gap |p - d| / (1 + |p| + |d|) asked for, on the internally scaled
  /// problem (scale invariant). 1e-8 gives t* to ~1e-8 absolute on the SPEC families.
  double gap_tolerance = 1e-8;
  /// Relative primal and dual residuals asked for (scaled problem). CSDP's default too; with
  /// 1e-9 the dual residual of the many-variable SPEC sizes (sf-h6: 79 variables) grows from
  /// 1e-11 to 4e-8 in the last steps, as mu falls below 1e-12, and the run stalls at a gap
  /// that already meets gap_tolerance (docs/lmi-solver.md).
  double feasibility_tolerance = 1e-8;
  /// Margin mode: |t*| within this is "marginal" (SPEC asks t* to 1e-7 absolute).
  double margin_tolerance = 1e-7;
  /// When the iteration ends short of gap_tolerance / feasibility_tolerance (a stall or a
  /// failed factorisation), the best iterate is reported as kOptimalInaccurate if its
  /// relative gap, complementarity (within 10x) and relative residuals are within these
  /// (each taken as at least its strict counterpart); otherwise kNumericalFailure.
  double inaccurate_gap_tolerance = 1e-6;
  double inaccurate_feasibility_tolerance = 1e-6;
  /// Relative residual of a normalised infeasibility certificate (Farkas Y or ray).
  double infeasibility_tolerance = 1e-8;
  /// Fraction of the distance to the boundary taken by a step, in (0, 1).
  double step_fraction = 0.95;
  /// Threads for the block loops (0: hardware concurrency). Results are bitwise the same
  /// for every thread count: blocks are cut into fixed chunks reduced in a fixed order.
  int num_threads = 1;
  SchurMethod schur = SchurMethod::kAuto;
  /// Dense or sparse coefficient storage per block (kAuto: from each block's size and fill).
  CoefficientStorage coefficient_storage = CoefficientStorage::kAuto;
  /// kAuto picks CHOLMOD when m >= sparse_min_vars and the Schur pattern's density is at
  /// most sparse_max_density.
  int sparse_min_vars = 300;
  double sparse_max_density = 0.05;
  /// Correct every dual direction by the least change that makes <F_i, dY> = r_i hold
  /// in floating point (a solve with the constant Gram matrix <F_i, F_j>, factorised
  /// once). Keeps the dual residual at rounding level, but the change is the same size in
  /// every direction, and where Y has tiny eigenvalues (near the optimum) it cuts the dual
  /// step to a few per cent: off by default (with it, SDPLIB control4 stalls at relative gap
  /// 2e-6 in 72 iterations, without it reaches 1.5e-7 in 26; docs/sdp.md, SDPLIB).
  bool project_dual_direction = false;
  /// Iterative refinement of each Newton direction against the dual Newton equation
  /// <F_i, dY> = r_i evaluated from the computed dY (at most this many extra solves with
  /// the same Schur factor per direction; 0: off). Near the optimum the Schur matrix is
  /// ill-conditioned and a direction solved only against the assembled matrix leaves a
  /// dual residual no step removes (docs/lmi-solver.md, "Why SDPLIB stalled").
  int direction_refinement_steps = 8;
  /// When the Cholesky of the assembled Schur matrix M fails (dense path), factor M from
  /// a Householder QR of the stacked per-block factors H (M = H^T H, cond(H) = sqrt(cond M))
  /// instead of shifting M's diagonal (docs/lmi-solver.md, "Why SDPLIB stalled").
  bool schur_qr_fallback = true;
  /// kMaxDet: indices of the blocks whose log det is in the objective.
  std::vector<int> logdet_blocks;

  // ---- Block generation (kMinimiseObjective, kMaximiseMargin; docs/lmi-solver.md) ----
  // The problem is solved over a subset of its blocks (a relaxation); every left-out block
  // is evaluated at the answer x; the violated ones are added and the relaxation solved
  // again, until x satisfies every block. Then x is feasible, hence optimal, for the whole
  // problem, and the relaxation's dual Y padded with zero blocks is dual feasible with the
  // same objective: that pair is the answer. A relaxation that is infeasible gives the whole
  // problem's Farkas certificate (padded); an unbounded one adds the blocks its ray violates.
  // Blocks are grouped by (size, diagonal, set of variables touched); small groups (the
  // normalisations P - tI, I - P of the SPEC families) are always kept.
  /// Use block generation when it applies (at least block_generation_min_blocks blocks).
  bool block_generation = true;
  /// Only problems with at least this many blocks (below it the whole problem is cheap).
  int block_generation_min_blocks = 200;
  /// Groups of at most this many blocks are always in the relaxation.
  int block_generation_keep_group = 4;
  /// Blocks of the large groups in the first relaxation (evenly spaced within each group,
  /// in proportion to the group sizes, at least one per group).
  int block_generation_initial = 24;
  /// A warm start: blocks put in the first relaxation besides the evenly spaced ones, e.g.
  /// the active blocks (BarrierSolverResult::active_block_indices) of a nearby problem of
  /// the same layout. Only the starting relaxation changes: the answer is still checked
  /// against every block. Indices must be in [0, number of blocks); default none.
  std::vector<int> block_generation_seed_blocks;
  /// Most violated blocks added per round (at most).
  int block_generation_add = 24;
  /// Relaxations solved before the whole problem is solved instead.
  int block_generation_max_rounds = 25;
  /// When block generation cannot finish (round limit, relaxation too large), solve the whole
  /// problem (true), or stop with kIterationLimit and the last relaxation's x, which is not
  /// an answer (false: for callers that treat a failed solve as "not found", such as a search
  /// over nearby problems, and would rather not pay for the whole problem).
  bool block_generation_whole_fallback = true;
  /// When the relaxation would hold more than this fraction of the blocks, the whole problem
  /// is solved instead (block generation no longer pays).
  double block_generation_max_fraction = 0.5;
  /// A left-out block is satisfied at x when F_b(x) - tol s_b I passes a Cholesky test,
  /// s_b = ||F_0^b||_F + sum_i |x_i| ||F_i^b||_F (scale invariant); the others ("violated or
  /// nearly active") are candidates. A ray d is checked the same way on sum_i d_i F_i^b with
  /// -infeasibility_tolerance in place of tol.
  double block_generation_tolerance = 1e-9;
  /// Print one line per iteration to stderr.
  bool verbose = false;

  bool IsValid(std::string* error) const;
};

struct BarrierSolverSummary {
  SolverStatus status = SolverStatus::kNumericalFailure;
  std::string message;
  SolveMode mode = SolveMode::kMinimiseObjective;
  /// Margin mode: t* (best primal-feasible t); NaN otherwise.
  double margin = 0.0;
  /// The mode's objective: c^T x (kMinimiseObjective, kMaximiseMargin),
  /// c^T x - sum log det (kMaxDet), -sum log det (kAnalyticCentre).
  double objective = 0.0;
  double primal_objective = 0.0;  ///< c^T x
  double dual_objective = 0.0;    ///< <F_0, Y>
  double gap = 0.0;               ///< primal - dual objective (original scaling)
  double relative_gap = 0.0;      ///< on the scaled problem
  double primal_residual = 0.0;   ///< ||sum x_i F_i - F_0 - Z||_F / (1 + ||F_0||_F), scaled
  double dual_residual = 0.0;     ///< ||c - A(Y)|| / (1 + ||c||), scaled
  /// Interior-point iterations, summed over every solve (relaxations and a fallback).
  int iterations = 0;
  /// Iterations whose Schur factor came from the QR of the stacked block factors (the
  /// Cholesky of the assembled M failed; schur_qr_fallback), summed like iterations.
  int schur_qr_iterations = 0;
  int num_vars = 0;
  int num_blocks = 0;
  bool sparse_schur = false;  ///< CHOLMOD was used
  int sparse_coefficient_blocks = 0;  ///< blocks whose coefficients were kept sparse
  int num_threads = 1;
  /// Block generation: relaxations solved (0: not used, the whole problem was solved).
  int block_generation_rounds = 0;
  /// Blocks in the problem that gave the answer (num_blocks unless block generation ended
  /// with a relaxation).
  int active_blocks = 0;
  /// Block generation ran but ended by solving the whole problem (round limit, relaxation
  /// too large, or a relaxation that failed while satisfying every left-out block).
  bool block_generation_fallback = false;
  // Time per phase, seconds.
  double setup_s = 0.0;
  double schur_s = 0.0;        ///< Schur complement assembly (and block factorisations)
  double factor_s = 0.0;       ///< Schur complement factorisation and solves
  double line_search_s = 0.0;  ///< directions, step lengths, updates
  double check_s = 0.0;        ///< block generation: evaluating the left-out blocks at x
  double total_s = 0.0;

  std::string BriefReport() const;
  std::string FullReport() const;
};

struct BarrierSolverResult {
  BarrierSolverSummary summary;
  /// The solution x (size num_vars); for kUnbounded, the ray.
  Eigen::VectorXd x;
  /// Z_b = F_b(x) = sum_i x_i F_i^b - F_0^b per block (for kUnbounded: sum_i x_i F_i^b).
  /// A diagonal block is a size x 1 column holding its diagonal.
  std::vector<Eigen::MatrixXd> slack;
  /// Y_b per block (same layout); for kInfeasible, the Farkas certificate normalised to
  /// <F_0, Y> = 1 with <F_i, Y> ~ 0; for kMaxDet / kAnalyticCentre, the barrier's dual
  /// estimate.
  std::vector<Eigen::MatrixXd> dual;
  /// Block generation: the blocks of the relaxation that gave the answer, in increasing
  /// order (the warm start of a nearby solve: BarrierSolverOptions::block_generation_seed_blocks);
  /// every block when the whole problem was solved.
  std::vector<int> active_block_indices;
};

class BarrierSolver {
 public:
  using Options = BarrierSolverOptions;
  using Summary = BarrierSolverSummary;
  using Result = BarrierSolverResult;

  explicit BarrierSolver(Options options = {});
  /// Solves `problem` in `mode`. Throws InputError for invalid options or a malformed
  /// problem (wrong sizes, var out of range, NaN); the outcome is in summary.status.
  Result Solve(const SdpProblem& problem, SolveMode mode) const;
  const Options& options() const { return options_; }

 private:
  Options options_;
};

/// Checks an SdpProblem's structure (sizes, var indices, sorted coefficients, finite
/// values, entries in the upper triangle). Throws InputError naming the block.
void ValidateSdpProblem(const SdpProblem& problem);

}  // namespace fzlmi::lmi

FZLMI_PUBLIC_END
