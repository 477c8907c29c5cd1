#pragma once
/// @file
/// Several runs of the closed loop integrated together: RK4 on W = 4 runs in lockstep, one run
/// per SIMD lane, for the verify campaign's thousands of runs. Each run's result (its summary,
/// final state, and every sample its observers see) is bit for bit what Simulate gives for it
/// alone, so a campaign's numbers do not depend on how runs are grouped, and `fzlmi simulate`
/// replays any run exactly (docs/architecture.md, "Batched integration").
///
/// Runs outside the batched kernel's scope (dopri5, a loop without the specialised two-link
/// layout, the Frobenius theta_g bound, a plant that is not a TwoLinkForm, irregular or
/// unnormalised fuzzy sets) are integrated one by one by Simulate, with the same results.

#include <Eigen/Core>
#include <span>
#include <vector>

#include "fzlmi/sim/simulator.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::sim {

/// Integrates every loops[i] from y0[i] with the same options, observers[i] seeing run i's
/// samples, as Simulate(*loops[i], y0[i], options, observers[i], &y_final[i]) would (y_final
/// may be empty). Throws InputError as Simulate does, before any run starts. After a completed
/// run, loops[i]->sample() holds the sample at t_end as after Simulate; after a run that
/// stopped early it is unspecified (the batched stages do not write it).
template <int N>
FZLMI_EXPORT  // as Simulate
std::vector<SimulationSummary> SimulateBatch(std::span<ClosedLoop<N>* const> loops, std::span<const Eigen::VectorXd> y0,
                                             const SimulationOptions& options,
                                             std::span<const std::vector<SampleObserver<N>*>> observers,
                                             std::span<Eigen::VectorXd> y_final = {});

extern template std::vector<SimulationSummary> SimulateBatch<2>(std::span<ClosedLoop<2>* const>,
                                                                std::span<const Eigen::VectorXd>,
                                                                const SimulationOptions&,
                                                                std::span<const std::vector<SampleObserver<2>*>>,
                                                                std::span<Eigen::VectorXd>);
extern template std::vector<SimulationSummary> SimulateBatch<Eigen::Dynamic>(
    std::span<ClosedLoop<Eigen::Dynamic>* const>, std::span<const Eigen::VectorXd>, const SimulationOptions&,
    std::span<const std::vector<SampleObserver<Eigen::Dynamic>*>>, std::span<Eigen::VectorXd>);

}  // namespace fzlmi::sim

FZLMI_PUBLIC_END
