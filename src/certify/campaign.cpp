#include "fzlmi/certify/campaign.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <mutex>
#include <thread>

#include "fzlmi/core/error.hpp"

namespace fzlmi::certify {

bool RunnerOptions::IsValid(std::string* why) const {
  if (jobs < 0) {
    if (why) *why = "jobs must be >= 0 (0: one per hardware thread)";
    return false;
  }
  if (!(progress_interval > 0.0) || !std::isfinite(progress_interval)) {
    if (why) *why = "progress_interval must be a positive number of seconds";
    return false;
  }
  return true;
}

int ResolveJobs(int jobs, int runs) {
  int j = jobs;
  if (j <= 0) {
    const unsigned hw = std::thread::hardware_concurrency();
    j = hw == 0 ? 1 : static_cast<int>(hw);
  }
  return std::max(1, std::min(j, std::max(runs, 1)));
}

void RunIndexed(int count, const RunnerOptions& options, const std::function<void(int)>& task) {
  RunGrouped(count, 1, options, [&](int first, int /*n*/) { task(first); });
}

void RunGrouped(int count, int group, const RunnerOptions& options, const std::function<void(int, int)>& task) {
  if (group < 1) throw InputError("campaign: the group size must be >= 1");
  std::string why;
  if (!options.IsValid(&why)) throw InputError("campaign: " + why);
  if (count < 0) throw InputError("campaign: negative number of runs");
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  if (count == 0) {
    if (options.progress) options.progress({0, 0, elapsed()});
    return;
  }
  const int groups = (count + group - 1) / group;
  const int jobs = ResolveJobs(options.jobs, groups);

  std::atomic<int> next{0};
  std::atomic<int> done{0};
  std::atomic<bool> stop{false};
  std::mutex mu;
  std::condition_variable cv;
  int failed_index = -1;
  std::exception_ptr failure;
  int workers_left = jobs;

  auto worker = [&] {
    for (;;) {
      if (stop.load(std::memory_order_relaxed)) break;
      const int g = next.fetch_add(1, std::memory_order_relaxed);
      if (g >= groups) break;
      const int i = g * group, n = std::min(group, count - i);
      try {
        task(i, n);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (failed_index < 0 || i < failed_index) {
          failed_index = i;
          failure = std::current_exception();
        }
        stop.store(true, std::memory_order_relaxed);
      }
      done.fetch_add(n, std::memory_order_relaxed);
    }
    std::lock_guard<std::mutex> lock(mu);
    --workers_left;
    cv.notify_all();
  };

  std::vector<std::thread> pool;
  pool.reserve(static_cast<size_t>(jobs));
  for (int j = 0; j < jobs; ++j) pool.emplace_back(worker);
  {
    std::unique_lock<std::mutex> lock(mu);
    const auto interval = std::chrono::duration<double>(options.progress_interval);
    while (workers_left > 0) {
      cv.wait_for(lock, interval, [&] { return workers_left == 0; });
      if (options.progress && workers_left > 0) {
        const CampaignProgress p{done.load(), count, elapsed()};
        lock.unlock();
        options.progress(p);
        lock.lock();
      }
    }
  }
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  if (options.progress) options.progress({done.load(), count, elapsed()});
}

ProgressBar::ProgressBar(std::ostream& out, std::string label, int width)
    : out_(out), label_(std::move(label)), width_(std::max(5, width)) {}

std::string FormatDuration(double seconds) {
  char buf[64];
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  if (seconds < 60.0) {
    std::snprintf(buf, sizeof buf, "%.1f s", seconds);
  } else if (seconds < 3600.0) {
    const long s = std::lround(seconds);
    std::snprintf(buf, sizeof buf, "%ld min %02ld s", s / 60, s % 60);
  } else {
    const long m = std::lround(seconds / 60.0);
    std::snprintf(buf, sizeof buf, "%ld h %02ld min", m / 60, m % 60);
  }
  return buf;
}

std::string ProgressBar::Format(const std::string& label, const CampaignProgress& p, int width) {
  const double frac = p.total > 0 ? static_cast<double>(p.done) / p.total : 1.0;
  const int filled = static_cast<int>(std::floor(frac * width + 1e-9));
  std::string bar(static_cast<size_t>(filled), '#');
  bar.append(static_cast<size_t>(std::max(0, width - filled)), '.');
  const std::string left = p.done > 0 ? FormatDuration(p.elapsed * (p.total - p.done) / p.done) : std::string("?");
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s [%s] %*d/%d %3d%%  elapsed %s  left %s", label.c_str(), bar.c_str(),
                static_cast<int>(std::to_string(p.total).size()), p.done, p.total,
                static_cast<int>(std::floor(frac * 100.0 + 1e-9)), FormatDuration(p.elapsed).c_str(), left.c_str());
  return buf;
}

void ProgressBar::Update(const CampaignProgress& p) {
  if (finished_) return;
  // Pad so a shorter line fully covers the previous one.
  out_ << '\r' << Format(label_, p, width_) << "    " << std::flush;
  drawn_ = true;
}

void ProgressBar::Finish() {
  if (finished_) return;
  finished_ = true;
  if (drawn_) out_ << '\n' << std::flush;
}

}  // namespace fzlmi::certify
