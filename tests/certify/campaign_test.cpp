// The campaign runner: results stored by index are identical for any number of threads,
// failures are reported deterministically, progress is reported and formatted.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

#include "fzlmi/certify/campaign.hpp"
#include "fzlmi/certify/run_random.hpp"
#include "fzlmi/core/error.hpp"

namespace fzlmi::certify {
namespace {

std::vector<double> Campaign(int runs, int jobs, std::uint64_t seed) {
  RunnerOptions o;
  o.jobs = jobs;
  return RunCampaign<double>(runs, o, [seed](int i) {
    RunRandom r(seed, static_cast<std::uint64_t>(i));
    double s = 0.0;
    // Uneven amounts of work so that threads finish out of order.
    for (int k = 0; k < 1000 + 500 * (i % 7); ++k) s += r.Uniform(-1.0, 1.0);
    return s;
  });
}

TEST(RunRandom, SameSeedAndIndexSameStreamOtherwiseDifferent) {
  RunRandom a(7, 3), b(7, 3), c(7, 4), d(8, 3);
  for (int k = 0; k < 100; ++k) {
    const auto x = a.NextBits();
    EXPECT_EQ(x, b.NextBits());
    EXPECT_NE(x, c.NextBits());
    EXPECT_NE(x, d.NextBits());
  }
  EXPECT_EQ(a.draws(), 100u);
}

TEST(RunRandom, UniformsInRangeWithTheRightMean) {
  RunRandom r(1, 0);
  double sum = 0.0;
  const int n = 200000;
  for (int k = 0; k < n; ++k) {
    const double u = r.Uniform(2.0, 5.0);
    ASSERT_GE(u, 2.0);
    ASSERT_LT(u, 5.0);
    sum += u;
  }
  EXPECT_NEAR(sum / n, 3.5, 0.01);  // sd of the mean 0.0019
  std::set<std::uint64_t> seen;
  for (int k = 0; k < 6000; ++k) seen.insert(r.Below(6));
  EXPECT_EQ(seen.size(), 6u);
  EXPECT_EQ(*seen.rbegin(), 5u);
  int plus = 0;
  for (int k = 0; k < 10000; ++k) plus += r.Sign() > 0;
  EXPECT_NEAR(plus, 5000, 250);
}

TEST(Campaign, IdenticalResultsForAnyNumberOfThreads) {
  const auto one = Campaign(97, 1, 42);
  ASSERT_EQ(one.size(), 97u);
  for (int jobs : {2, 3, 8}) {
    const auto many = Campaign(97, jobs, 42);
    ASSERT_EQ(many.size(), one.size());
    for (size_t i = 0; i < one.size(); ++i) EXPECT_EQ(one[i], many[i]) << "run " << i << " jobs " << jobs;
  }
  const auto other = Campaign(97, 2, 43);
  EXPECT_NE(one[0], other[0]);
}

TEST(Campaign, EveryIndexRunsOnce) {
  std::vector<std::atomic<int>> hits(500);
  RunnerOptions o;
  o.jobs = 4;
  RunIndexed(500, o, [&](int i) { hits[static_cast<size_t>(i)].fetch_add(1); });
  for (auto& h : hits) EXPECT_EQ(h.load(), 1);
  RunIndexed(0, o, [&](int) { FAIL() << "no run expected"; });
}

TEST(Campaign, LowestFailingIndexIsRethrownWhateverTheJobs) {
  for (int jobs : {1, 2, 4}) {
    RunnerOptions o;
    o.jobs = jobs;
    try {
      RunIndexed(200, o, [](int i) {
        if (i == 37 || i == 150) throw std::runtime_error("run " + std::to_string(i));
      });
      FAIL() << "expected a failure";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "run 37") << "jobs " << jobs;
    }
  }
}

TEST(Campaign, ProgressIsReportedAndEndsAtTheTotal) {
  RunnerOptions o;
  o.jobs = 2;
  o.progress_interval = 0.001;
  std::vector<CampaignProgress> seen;
  o.progress = [&](const CampaignProgress& p) { seen.push_back(p); };
  RunIndexed(50, o, [](int) {
    volatile double x = 0;
    for (int k = 0; k < 20000; ++k) x = x + std::sqrt(static_cast<double>(k));
  });
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.back().done, 50);
  EXPECT_EQ(seen.back().total, 50);
  for (size_t k = 1; k < seen.size(); ++k) EXPECT_GE(seen[k].done, seen[k - 1].done);
}

TEST(Campaign, GroupsAreFixedByIndexAndProgressCountsIndices) {
  for (int jobs : {1, 2, 3}) {
    std::vector<std::atomic<int>> hits(10);
    std::vector<std::pair<int, int>> groups(3, {-1, -1});
    RunnerOptions o;
    o.jobs = jobs;
    o.progress_interval = 0.001;
    int last_done = -1;
    o.progress = [&](const CampaignProgress& p) { last_done = p.done; };
    RunGrouped(10, 4, o, [&](int first, int n) {
      groups[static_cast<size_t>(first / 4)] = {first, n};
      for (int i = first; i < first + n; ++i) hits[static_cast<size_t>(i)].fetch_add(1);
    });
    for (auto& h : hits) EXPECT_EQ(h.load(), 1) << "jobs " << jobs;
    EXPECT_EQ(groups[0], std::make_pair(0, 4));
    EXPECT_EQ(groups[1], std::make_pair(4, 4));
    EXPECT_EQ(groups[2], std::make_pair(8, 2));  // the last group holds the rest
    EXPECT_EQ(last_done, 10);
  }
  RunnerOptions o;
  EXPECT_THROW(RunGrouped(10, 0, o, [](int, int) {}), InputError);
}

TEST(Campaign, InvalidOptionsAreInputErrors) {
  RunnerOptions o;
  o.jobs = -1;
  EXPECT_THROW(RunIndexed(3, o, [](int) {}), InputError);
  o.jobs = 1;
  o.progress_interval = 0;
  EXPECT_THROW(RunIndexed(3, o, [](int) {}), InputError);
  EXPECT_EQ(ResolveJobs(8, 3), 3);
  EXPECT_GE(ResolveJobs(0, 100), 1);
}

TEST(ProgressBar, FormatShowsCountsElapsedAndTimeLeft) {
  const std::string s = ProgressBar::Format("verify", {250, 1000, 10.0}, 20);
  EXPECT_EQ(s, "verify [#####...............]  250/1000  25%  elapsed 10.0 s  left 30.0 s");
  EXPECT_NE(ProgressBar::Format("v", {0, 10, 0.5}, 10).find("left ?"), std::string::npos);
  EXPECT_EQ(FormatDuration(125.0), "2 min 05 s");
  EXPECT_EQ(FormatDuration(7260.0), "2 h 01 min");
  std::ostringstream out;
  ProgressBar bar(out, "v", 10);
  bar.Update({1, 2, 1.0});
  bar.Update({2, 2, 2.0});
  bar.Finish();
  bar.Finish();
  const std::string text = out.str();
  EXPECT_EQ(std::count(text.begin(), text.end(), '\r'), 2);
  EXPECT_EQ(text.back(), '\n');
}

}  // namespace
}  // namespace fzlmi::certify
