#pragma once
/// @file
/// A deterministic parallel campaign: runs 0..N-1 on a pool of std::threads that take the
/// next index from a shared counter; each run's result is stored at its index, so any
/// reduction done afterwards in index order gives the same numbers whatever the number
/// of threads. Progress is reported from the calling thread only (workers never call
/// back), at a fixed interval.

#include <chrono>
#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::certify {

struct CampaignProgress {
  int done = 0;           ///< runs finished
  int total = 0;          ///< runs in the campaign
  double elapsed = 0.0;   ///< seconds since the campaign started
};

struct RunnerOptions {
  /// Worker threads; 0 means one per hardware thread. Capped at the number of runs.
  int jobs = 0;
  /// Called on the calling thread every `progress_interval` seconds and once at the end.
  std::function<void(const CampaignProgress&)> progress;
  double progress_interval = 0.2;  ///< seconds

  bool IsValid(std::string* why) const;
};

/// The number of threads `jobs` resolves to for `runs` runs (>= 1).
int ResolveJobs(int jobs, int runs);

/// Runs `task(i)` for every i in [0, count). `task` must be safe to call concurrently for
/// different i. If runs throw, no new run starts, the runs in flight finish, and the
/// exception of the lowest failing index is rethrown (the same one whatever --jobs: every
/// index below a started one has been started).
void RunIndexed(int count, const RunnerOptions& options, const std::function<void(int)>& task);

/// RunIndexed over fixed groups of indices: task(first, n) for first = 0, group, 2 group, ...
/// with n = min(group, count - first), the groups on the pool as RunIndexed's indices (so what
/// each task computes does not depend on the thread count). Progress counts indices.
void RunGrouped(int count, int group, const RunnerOptions& options, const std::function<void(int, int)>& task);

/// RunIndexed collecting each run's result at its index.
template <class Result>
std::vector<Result> RunCampaign(int count, const RunnerOptions& options, const std::function<Result(int)>& run) {
  std::vector<std::optional<Result>> slots(static_cast<size_t>(count < 0 ? 0 : count));
  RunIndexed(count, options, [&](int i) { slots[static_cast<size_t>(i)].emplace(run(i)); });
  std::vector<Result> out;
  out.reserve(slots.size());
  for (auto& s : slots) out.push_back(std::move(*s));
  return out;
}

/// A one-line progress bar with elapsed time and an estimate of the time left
/// ("verify [#######.............]  350/1000  35%  elapsed 12.1 s  left 22.5 s"),
/// redrawn in place with '\r'. Show it only on a terminal (the caller decides).
class ProgressBar {
 public:
  ProgressBar(std::ostream& out, std::string label, int width = 30);
  void Update(const CampaignProgress& p);
  /// Ends the line (once).
  void Finish();
  /// The text of the bar for `p` (no '\r'); the estimate of the time left is
  /// elapsed * (total - done) / done, "?" before the first run finishes.
  static std::string Format(const std::string& label, const CampaignProgress& p, int width);

 private:
  std::ostream& out_;
  std::string label_;
  int width_;
  bool drawn_ = false;
  bool finished_ = false;
};

/// Seconds as "12.3 s", "4 min 05 s" or "1 h 02 min".
std::string FormatDuration(double seconds);

}  // namespace fzlmi::certify

FZLMI_PUBLIC_END
