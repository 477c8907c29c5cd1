#pragma once
/// @file
/// internal: the interior-point engine on an SdpLayout: block state, chunked parallel
/// loops with fixed-order reductions, Schur assembly, the primal-dual predictor-corrector
/// iteration (RunPrimalDual, in the named steps below) and the damped-Newton barrier
/// iteration (Centre).

#include <Eigen/Core>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "block_kernels.hpp"
#include "fzlmi/lmi/barrier_solver.hpp"
#include "schur_system.hpp"
#include "sdp_layout.hpp"

namespace fzlmi::lmi::internal {

/// Blocks cut into contiguous chunks by estimated work; the cut depends on the problem
/// only, never on the thread count, and every reduction sums chunk partials in chunk
/// order, so the results are bitwise the same for any number of threads.
struct Chunks {
  std::vector<int> begin;  ///< size K+1
  int count() const { return static_cast<int>(begin.size()) - 1; }
};
Chunks MakeChunks(const SdpLayout& L, std::size_t values_per_partial);

/// Runs fn(chunk, thread) for every chunk on `threads` threads (static assignment of
/// contiguous chunk ranges); with one thread it runs inline and allocates nothing.
template <typename F>
void ParallelFor(int num_chunks, int threads, const F& fn) {
  threads = std::max(1, std::min(threads, num_chunks));
  auto body = [&](int t) {
    const int lo = num_chunks * t / threads, hi = num_chunks * (t + 1) / threads;
    for (int k = lo; k < hi; ++k) fn(k, t);
  };
  if (threads == 1) {
    body(0);
    return;
  }
  std::vector<std::thread> pool;
  pool.reserve(threads - 1);
  for (int t = 1; t < threads; ++t) pool.emplace_back(body, t);
  body(0);
  for (auto& th : pool) th.join();
}

/// The outcome of the primal-dual iteration, in the scaled problem's terms.
struct PdOutcome {
  SolverStatus status = SolverStatus::kNumericalFailure;
  std::string message;
  int iterations = 0;
  double pobj = 0, dobj = 0, relgap = 0, pres = 0, dres = 0;
  double schur_s = 0, factor_s = 0, line_s = 0;
  int qr_factorisations = 0;  ///< iterations whose Schur factor came from the QR of H
  bool sparse = false;
};

/// Why the primal-dual iteration ended. The steps of PdEngine::RunPrimalDual pass this
/// between them; the status and the message follow from it (StatusOf, MessageOf).
enum class PdStop {
  kConverged,          ///< kOptimal: gap, residuals and complementarity within tolerance
  kFarkasCertificate,  ///< kInfeasible: Y with <F_0, Y> > 0, A(Y) ~ 0
  kPrimalRay,          ///< kUnbounded: x with c^T x < 0, sum x_i F_i >= 0
  kIterationLimit,     ///< kIterationLimit
  kLostDefiniteness,   ///< kNumericalFailure: the Cholesky of Z or Y failed
  kSchurFailure,       ///< kNumericalFailure: no factor of the Schur complement
  kStalled,            ///< kNumericalFailure: no progress (StallMonitor)
};
SolverStatus StatusOf(PdStop stop);
const char* MessageOf(PdStop stop);

/// The scalar measures of an iterate of the scaled problem (PdEngine::Measure).
struct PdMeasures {
  double pobj = 0;     ///< cbar^T x
  double dobj = 0;     ///< <F_0, Y>
  double zy = 0;       ///< <Z, Y>
  double pres = 0;     ///< ||F(x) - Z||_F / (1 + ||F_0||_F)
  double dres = 0;     ///< ||c - A(Y)|| / (1 + ||c||)
  double ray_res = 0;  ///< ||sum x_i F_i - Z||_F: the residual of x as a primal ray
  double ay_norm = 0;  ///< ||A(Y)||: the residual of Y as a Farkas certificate
  /// |pobj - dobj| / (1 + |pobj| + |dobj|).
  double RelativeGap() const { return std::abs(pobj - dobj) / (1.0 + std::abs(pobj) + std::abs(dobj)); }
  /// <Z, Y> / (1 + |pobj| + |dobj|).
  double RelativeComplementarity() const { return zy / (1.0 + std::abs(pobj) + std::abs(dobj)); }
  /// max(relative gap, pres, dres): what "best iterate" and "progress" are measured by.
  double Merit() const { return std::max({RelativeGap(), pres, dres}); }
};

/// The termination test of iteration `it`, in this order: converged (gap, residuals
/// within gap_tolerance / feasibility_tolerance and complementarity within 10x the gap
/// tolerance), a Farkas certificate (dobj > 0, ||A(Y)|| / dobj <= infeasibility_tolerance),
/// a primal ray (pobj < 0, ||sum x_i F_i - Z|| / -pobj <= infeasibility_tolerance), the
/// iteration limit (it >= max_iterations). Empty: iterate on. The certificate tests are
/// CSDP's (Borchers 1999, sec. 4) on the normalised certificates.
std::optional<PdStop> TestTermination(const PdMeasures& m, int it, const BarrierSolverOptions& opt);

/// Whether an unconverged iterate is an answer to the reduced tolerances (the convergence
/// test with inaccurate_gap_tolerance, inaccurate_feasibility_tolerance, each at least its
/// strict counterpart): OSQP's "solved inaccurate", CSDP's "partial success".
bool WithinReducedTolerances(const PdMeasures& m, const BarrierSolverOptions& opt);

/// The infeasible start Z = eta I, Y = xi I (x = 0).
struct InitialPoint {
  double eta = 1.0, xi = 1.0;
};
/// eta = 10 max_b max(||F_0^b||, max_i ||F_i^b||) makes Z dominate every block's data;
/// xi = 10 max_i (1 + |c_i|) / sum_b ||F_i^b|| sqrt(n_b) bounds <F_i, Y> below by c's
/// size (a zero maximum counts as 1). The spirit of SDPT3's (Toh-Todd-Tutuncu 1999) and
/// CSDP's (Borchers 1999) rules, without their absolute floor of 10, which is far off
/// scale for problems of thousands of blocks. Norms are Frobenius, of the layout's data.
InitialPoint InfeasibleStart(const SdpLayout& L);

/// Mehrotra's centring parameter sigma = (mu_aff / mu)^e, clamped to [0, 1], with SDPT3's
/// exponent e = max(1, 3 min(ap, ad)^2): less aggressive after short predictor steps
/// (Mehrotra, SIAM J. Optim. 2 (1992); Toh-Todd-Tutuncu 1999). 0 when mu <= 0.
/// ap, ad: the predictor's step lengths (at most 1); mu_aff: mu after them.
double CentringParameter(double mu, double mu_aff, double ap, double ad);

/// The fraction of the step to the boundary taken: SDPT3's gamma = 0.9 + 0.09 min(ap, ad)
/// of the predictor's step lengths, capped by step_fraction + (1 - step_fraction) / 2 so
/// that a smaller step_fraction asks for more caution.
double StepFraction(double step_fraction, double ap, double ad);

/// The stall test: no new best merit (by a factor 0.999) for kPlateau iterations, or
/// kTiny steps in a row with max(ap, ad) < 1e-7. An interior-point merit is not monotone,
/// so only a long plateau counts.
struct StallMonitor {
  static constexpr int kPlateau = 20;
  static constexpr int kTiny = 3;
  double best_merit = std::numeric_limits<double>::infinity();
  int plateau = 0;  ///< iterations since the last new best
  int tiny = 0;     ///< consecutive tiny steps
  /// Records an iteration of merit `merit` (before its step) and steps ap, ad; true when
  /// the run has stalled.
  bool Stalled(double merit, double ap, double ad);
};

/// The predictor (affine-scaling) step: the Newton direction with sigma = 0.
struct PredictorStep {
  /// kLostDefiniteness or kSchurFailure: no direction was computed.
  std::optional<PdStop> failure;
  double ap = 0, ad = 0;  ///< min(1, the largest steps keeping Z, Y positive definite)
  /// ||r - A(dY)|| before and after refinement against the operator (of the kept factor).
  double err_before = std::numeric_limits<double>::infinity();
  double err_after = std::numeric_limits<double>::infinity();
  bool qr = false;  ///< the Schur factor kept came from the QR of H (schur_qr_fallback)
};

/// The corrector step: the Newton direction with sigma mu and the second-order term.
struct CorrectorStep {
  double err_before = 0, err_after = 0;  ///< ||r - A(dY)|| before and after refinement
  int refinement_steps = 0;
};

/// The primal and dual step lengths taken.
struct StepPair {
  double ap = 0, ad = 0;
};

/// How PdEngine::Centre ended: kOptimal (x is the centre to the tolerance), kIterationLimit,
/// kUnbounded (the iterates diverge: the barrier has no minimiser) or kNumericalFailure
/// (strict feasibility lost, the Hessian not factorisable, no decrease), with a message.
struct CentreOutcome {
  SolverStatus status = SolverStatus::kNumericalFailure;
  std::string message;
  bool centred() const { return status == SolverStatus::kOptimal; }
};

class PdEngine {
 public:
  PdEngine(const SdpLayout& layout, const BarrierSolverOptions& options);

  /// Primal-dual path following from the infeasible start (HKM direction, Mehrotra's
  /// predictor-corrector; docs/lmi-solver.md). On return x, Z, Y hold the final iterate
  /// (or the certificate, see PdOutcome::status).
  PdOutcome RunPrimalDual();
  /// Damped Newton on phi(x) = lin^T x - sum_b w_b log det F_b(x) from a strictly
  /// feasible x (set by the caller); weights per block. Newton steps are added to
  /// *iterations.
  CentreOutcome Centre(const Eigen::VectorXd& lin, const std::vector<double>& weights, int max_steps,
                       int* iterations);
  bool sparse() const { return schur_.sparse(); }
  int threads() const { return threads_; }
  double timing_schur = 0, timing_factor = 0, timing_line = 0;
  /// Sets Z = F(x) for every block; false if some block is not positive definite.
  bool SetSlackFromX();
  /// log det of block b's Z (which must hold its Cholesky-able value).
  double BlockLogDet(int b);

  const SdpLayout& L;
  const BarrierSolverOptions& opt;
  Eigen::VectorXd x;
  std::vector<double> Z, Y;
  // Certificate kinds found by RunPrimalDual.
  Eigen::VectorXd ray;  ///< kUnbounded: the scaled ray (cbar^T ray = -1)

 private:
  friend struct PdEngineTestAccess;  // tests/lmi/pd_engine_test.cpp

  /// The best iterate met (by PdMeasures::Merit): an interior-point method near the limit
  /// of its working accuracy can drift away from a point it has passed, and a run that
  /// does not converge reports the best point met, not the last one.
  struct BestIterate {
    double merit = std::numeric_limits<double>::infinity();
    int iteration = -1;
    Eigen::VectorXd x;
    std::vector<double> Z, Y;
  };

  // ---- The steps of RunPrimalDual, in the order it calls them ----
  /// x = 0, Z = eta I, Y = xi I.
  void SetInitialPoint(const InitialPoint& p);
  /// R = F(x) - Z, A(Y), r = c - A(Y) and the measures of the current iterate.
  void Measure();
  /// The measures into *out (objectives, relative gap, residuals, iterations).
  void CopyMeasures(int iterations, PdOutcome* out) const;
  /// Keeps x, Z, Y as best_ if `merit` beats the best so far.
  void KeepBest(int iteration, double merit);
  /// The predictor: block factors and the Schur complement (FactorBlocks), its Cholesky,
  /// the right-hand side and the direction with sigma = 0, refined against the operator;
  /// when the Cholesky failed (or was shifted) the factor from the QR of H is tried too
  /// and the direction with the smaller ||r - A(dY)|| kept (schur_qr_fallback); then the
  /// step maxima of the affine direction. Adds the time to out's schur_s, factor_s, line_s.
  PredictorStep ComputePredictor(PdOutcome* out);
  /// mu after the predictor's steps, <Z + ap dZ, Y + ad dY> / n.
  double PredictedMu(const PredictorStep& p);
  /// Mehrotra's second-order term C = dZ_aff dY_aff (per block; diagonal blocks entrywise).
  void SecondOrderTerm();
  /// The corrector direction with centring sigma_mu and the second-order term C, from the
  /// predictor's Schur factor, refined against the operator. Adds the time to out.
  CorrectorStep ComputeCorrector(double sigma_mu, PdOutcome* out);
  /// Step lengths: gamma times the largest steps keeping Z + ap dZ and Y + ad dY positive
  /// definite (at most 1), then backtracked by 0.8 (at most 40 times, then 0) until the
  /// Cholesky the next iteration runs succeeds (CSDP's linesearch backs off the same way).
  StepPair StepLengths(double gamma);
  /// x += ap dx, Z += ap dZ, Y += ad dY.
  void TakeStep(const StepPair& s);
  /// Ends a run that did not converge: back to the best iterate if the last one is worse,
  /// the measures and StatusOf(stop) into *out; a kNumericalFailure whose iterate is
  /// WithinReducedTolerances becomes kOptimalInaccurate.
  PdOutcome EndUnconverged(PdStop stop, int iterations, PdOutcome* out);

  // ---- Pieces of the steps ----
  bool FactorBlocks(bool barrier);  // LZ, LY, Zi, and Schur assembly
  void Rhs(double sigma_mu, bool corrector, const Eigen::VectorXd& r);
  void Directions(double sigma_mu, bool corrector);
  /// dx from the current Schur factor and rhs_, then dZ, dY and their refinement.
  void SolveDirection(double sigma_mu, bool corrector, double* err_before, double* err_after);
  void StepMaxima(double cap_p, double cap_d, double* ap, double* ad);
  void DirectionDots(double* dzy, double* zdy, double* dzdy);
  void ProjectDualDirection();
  double DirectionDualError();
  bool FactorSchurByQr();
  int RefineDirection(double sigma_mu, bool corrector, double* err_before, double* err_after);
  bool DefiniteAfterStep(int side, double a);
  void AssembleGram();
  /// mu = <Z, Y> / n of the current iterate (n = sum of block sizes, at least 1).
  double Mu() const;

  Chunks chunks_;
  int threads_ = 1;
  std::vector<Workspace> ws_;
  const std::vector<double>* barrier_weights_ = nullptr;
  SchurSystem schur_;
  SchurSystem gram_;  ///< G_ij = <F_i, F_j>, factorised once: projects dY onto A(dY) = r
  bool gram_ok_ = false;
  Eigen::VectorXd gw_, ge_;
  std::vector<double> schur_partial_;  // K * num_values (dense lower or sparse values)
  std::vector<double> vec_partial_;    // K * m
  std::vector<double> scal_partial_;   // K * 8
  std::vector<char> ok_;
  std::vector<double> mp_, md_;
  // Block state.
  std::vector<double> R_, LZ_, LY_, Zi_, LI_, dZ_, dY_, C_;  // LI_ = LZ^-1 (dense blocks)
  Eigen::VectorXd AY_, rhs_, dx_, r_, dx_save_, dx_alt_;
  Eigen::MatrixXd qr_buf_;  // [R; rows of H] for FactorSchurByQr
  Eigen::HouseholderQR<Eigen::MatrixXd> qr_;
  std::vector<double> qr_h_, qr_g_, qr_f_;  // FactorSchurByQr's per-block H, Gram, expanded F_j
  PdMeasures meas_;  ///< of the current iterate (scaled problem), set by Measure
  BestIterate best_;
};

}  // namespace fzlmi::lmi::internal
