#pragma once
/// @file
/// internal: the interior-point engine on an SdpLayout: block state, chunked parallel
/// loops with fixed-order reductions, Schur assembly, the primal-dual predictor-corrector
/// iteration and the damped-Newton barrier iteration.

#include <Eigen/Core>
#include <Eigen/QR>
#include <algorithm>
#include <thread>
#include <string>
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

  /// Primal-dual path following from the infeasible start. On return x, Z, Y hold the
  /// final iterate (or the certificate, see PdOutcome::status).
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
  void Measure();
  bool FactorBlocks(bool barrier);  // LZ, LY, Zi, and Schur assembly
  void Rhs(double sigma_mu, bool corrector, const Eigen::VectorXd& r);
  void Directions(double sigma_mu, bool corrector);
  void StepMaxima(double cap_p, double cap_d, double* ap, double* ad);
  void DirectionDots(double* dzy, double* zdy, double* dzdy);
  void ProjectDualDirection();
  double DirectionDualError();
  bool FactorSchurByQr();
  int RefineDirection(double sigma_mu, bool corrector, double* err_before, double* err_after);
  bool DefiniteAfterStep(int side, double a);
  void AssembleGram();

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
  // Measures of the current iterate (scaled problem).
  double pobj_ = 0, dobj_ = 0, zy_ = 0, pres_ = 0, dres_ = 0, ray_res_ = 0, ay_norm_ = 0;
};

}  // namespace fzlmi::lmi::internal
