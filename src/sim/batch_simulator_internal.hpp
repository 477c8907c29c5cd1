#pragma once
/// @file
/// The batched integration's choices, exposed for tests and benchmarks.

#include <span>
#include <vector>

#include "fzlmi/sim/batch_simulator.hpp"

namespace fzlmi::sim::internal {

/// Which compiled variant of the batched kernel runs. kAuto (SimulateBatch): the AVX2 one where
/// the CPU has AVX2, else no batching (Simulate per run: the baseline variant gives the same
/// bits but is slower than the scalar path); kBaseline, kAvx2 force one (tests, benchmarks).
enum class BatchVariant { kAuto, kBaseline, kAvx2 };

/// True when the CPU runs the AVX2 variant.
bool BatchAvx2Available();

/// True when these loops are integrated by the batched kernel (not one by one) with `options`.
bool BatchInScope(std::span<ClosedLoop<2>* const> loops, const SimulationOptions& options);

/// SimulateBatch<2> with the variant chosen (kAvx2 on a CPU without it throws std::logic_error).
std::vector<SimulationSummary> SimulateBatchWith(BatchVariant variant, std::span<ClosedLoop<2>* const> loops,
                                                 std::span<const Eigen::VectorXd> y0, const SimulationOptions& options,
                                                 std::span<const std::vector<SampleObserver<2>*>> observers,
                                                 std::span<Eigen::VectorXd> y_final);

}  // namespace fzlmi::sim::internal
