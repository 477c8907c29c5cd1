#pragma once
/// @file
/// Time integration of the closed loop: fixed-step classical RK4 (default, dt = 1e-4) or the
/// adaptive Dormand-Prince 5(4) pair with error control. After every accepted step the
/// adaptive parameters are restored onto their sets (ClosedLoop::Restore), so the projection's
/// bounds hold at every sample. Observers see every accepted step. Divergence (a non-finite
/// value, or |x|, |x_hat| beyond a limit) stops the run with a status, not an exception.
///
/// The sign() in tau_d: the right-hand side is evaluated as it stands at every stage (sign(0)
/// = 0). RK4 steps across the switch with a local error O(dt) at that step only; dopri5's
/// error control shrinks the step around a switch. See docs/simulation.md.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "fzlmi/sim/closed_loop.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::sim {

enum class IntegratorKind { kRk4, kDopri5 };
const char* ToString(IntegratorKind k);

struct SimulationOptions {
  double t_end = 20.0;  ///< s; the paper's figures span 20 s
  double dt = 1e-4;     ///< s; RK4 step, and dopri5's first trial step
  IntegratorKind integrator = IntegratorKind::kRk4;
  double rtol = 1e-6;   ///< dopri5 relative tolerance, >= kMinTolerance
  double atol = 1e-8;   ///< dopri5 absolute tolerance, >= kMinTolerance
  /// s; dopri5 stops (kStepSizeTooSmall) when it needs a step below this, or below
  /// 10 eps |t| (where t + h would no longer move t).
  double dt_min = 1e-12;
  double dt_max = 1e-2;   ///< s; dopri5 largest step
  /// s; dopri5 lands exactly on multiples of this (so recorders sample a uniform grid).
  /// 0 disables. RK4 ignores it.
  double output_dt = 1e-2;
  /// A run whose |x|_inf or |x_hat|_inf exceeds this is stopped as diverged.
  double divergence_limit = 1e6;
  /// The step budget: accepted plus rejected steps; the run stops (kMaxSteps) when it is spent.
  long long max_steps = kDefaultMaxSteps;

  /// The default step budget: 50 times the steps of the paper's 20 s RK4 run (2e5).
  static constexpr long long kDefaultMaxSteps = 10'000'000LL;
  /// The largest budget a config may ask for.
  static constexpr long long kMaxMaxSteps = 1'000'000'000LL;
  /// The floor of rtol and atol: dopri5's error estimate is a difference of two solutions,
  /// each rounded to ~eps = 2.2e-16 relative per operation over seven stages; a tolerance
  /// below ~450 eps asks the estimate to resolve its own rounding, so the step shrinks to
  /// dt_min instead of converging (MATLAB's ode45 raises RelTol to 100 eps for the same
  /// reason). The arm's states and estimates are of order 1 in SI units, so the same floor
  /// holds for atol at a zero crossing.
  static constexpr double kMinTolerance = 1e-13;

  /// False (with the reason) for non-finite or non-positive times and tolerances,
  /// tolerances below kMinTolerance, dt > t_end, dt_min > dt_max, max_steps outside
  /// [1, kMaxMaxSteps]. `field`, when given, receives the option at fault ("t_end", "rtol").
  bool IsValid(std::string* why, std::string* field = nullptr) const;
  /// False (with the reason; `field` = "t_end") when the run cannot finish within
  /// max_steps: RK4 takes ceil(t_end / dt) steps, dopri5 at least t_end / min(dt_max,
  /// output_dt). Checked up front by the config readers; Simulate itself only stops with
  /// kMaxSteps when the budget is spent.
  bool FitsStepBudget(std::string* why, std::string* field = nullptr) const;
};

enum class Termination {
  kCompleted,          ///< reached t_end
  kDiverged,           ///< a non-finite value or a state beyond divergence_limit
  kStepSizeTooSmall,   ///< dopri5 needed a step below dt_min (or 10 eps |t|)
  kMaxSteps,           ///< the step budget max_steps was spent before t_end
};
const char* ToString(Termination t);

struct SimulationSummary {
  Termination termination = Termination::kCompleted;
  std::string message;
  IntegratorKind integrator = IntegratorKind::kRk4;
  double t_final = 0.0;
  long long steps = 0;                   ///< accepted steps
  long long rejected_steps = 0;          ///< dopri5 only
  long long derivative_evaluations = 0;
  double min_step = 0.0, max_step = 0.0;  ///< accepted step sizes
  long long restorations = 0;            ///< steps after which a parameter had left its set
  double max_restoration = 0.0;          ///< the largest such excursion, before restoring
  double wall_s = 0.0;                   ///< wall-clock time of the integration

  bool diverged() const { return termination == Termination::kDiverged; }
  std::string BriefReport() const;
  std::string FullReport() const;
};

namespace internal {
/// The message of a kMaxSteps stop at time t (shared by Simulate and SimulateBatch).
std::string StepBudgetSpent(const SimulationOptions& options, double t);
}  // namespace internal

/// Integrates `system` from y0 over [0, t_end]. Throws InputError if options or y0 are invalid.
/// `y_final`, when given, receives the last accepted state.
template <int N>
FZLMI_EXPORT  // a function template: its instantiations are exported with it (not constrained by Eigen's types)
SimulationSummary Simulate(ClosedLoop<N>& system, const Eigen::VectorXd& y0, const SimulationOptions& options,
                           const std::vector<SampleObserver<N>*>& observers, Eigen::VectorXd* y_final = nullptr);

extern template SimulationSummary Simulate<2>(ClosedLoop<2>&, const Eigen::VectorXd&, const SimulationOptions&,
                                              const std::vector<SampleObserver<2>*>&, Eigen::VectorXd*);
extern template SimulationSummary Simulate<Eigen::Dynamic>(ClosedLoop<Eigen::Dynamic>&, const Eigen::VectorXd&,
                                                           const SimulationOptions&,
                                                           const std::vector<SampleObserver<Eigen::Dynamic>*>&,
                                                           Eigen::VectorXd*);

}  // namespace fzlmi::sim

FZLMI_PUBLIC_END
