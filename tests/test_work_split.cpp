// The speed-weighted split of the step's parallel loops (dem/work_split.hpp): its ranges always
// cover a loop exactly once, in order, and its shares go to the threads' relative speeds.
#include "dem/work_split.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

using namespace dem;

namespace {

// One update's worth of passes in which thread t processes its share at `speed[t]` (shares per s).
void run_passes(WorkSplit& split, const std::vector<double>& speed) {
  const int threads = static_cast<int>(speed.size());
  for (int pass = 0; pass < WorkSplit::passes_per_update; ++pass) {
    for (int t = 0; t < threads; ++t) split.record(t, split.share(t) / speed[t]);
    split.end_pass(threads);
  }
}

void expect_exact_cover(const WorkSplit& split, int threads, std::int64_t n) {
  std::int64_t next = 0;
  for (int t = 0; t < threads; ++t) {
    const auto [lo, hi] = split.range(t, threads, n);
    EXPECT_EQ(lo, next) << "thread " << t << " of " << threads << ", n = " << n;
    EXPECT_LE(lo, hi);
    next = hi;
  }
  EXPECT_EQ(next, n) << threads << " threads, n = " << n;
}

}  // namespace

TEST(WorkSplit, RangesCoverTheLoopExactlyOnceInOrderWhateverTheShares) {
  for (int threads = 1; threads <= 5; ++threads) {
    WorkSplit split;
    for (const std::int64_t n : {0, 1, 3, 255, 1000}) expect_exact_cover(split, threads, n);  // before any pass
    split.end_pass(threads);
    std::vector<double> speed(threads);
    for (int round = 0; round < 6; ++round) {
      for (int t = 0; t < threads; ++t) speed[t] = 1.0 + ((t * 7 + round * 3) % 5);  // unequal, changing
      run_passes(split, speed);
      for (const std::int64_t n : {0, 1, 3, 255, 1000}) expect_exact_cover(split, threads, n);
    }
  }
}

TEST(WorkSplit, SharesGoToTheThreadsRelativeSpeeds) {
  WorkSplit split;
  split.end_pass(3);
  EXPECT_DOUBLE_EQ(split.share(0), 1.0 / 3.0);
  for (int update = 0; update < 12; ++update) run_passes(split, {2.0, 2.0, 1.0});
  // Halfway each update: after 12 the shares are within 2^-12 of the speeds' (0.4, 0.4, 0.2).
  EXPECT_NEAR(split.share(0), 0.4, 1e-3);
  EXPECT_NEAR(split.share(1), 0.4, 1e-3);
  EXPECT_NEAR(split.share(2), 0.2, 1e-3);
  const auto [lo, hi] = split.range(2, 3, 1000);
  EXPECT_EQ(hi, 1000);
  EXPECT_NEAR(static_cast<double>(hi - lo), 200.0, 2.0);
  // Equal speeds bring the shares back to equal.
  for (int update = 0; update < 12; ++update) run_passes(split, {1.0, 1.0, 1.0});
  for (int t = 0; t < 3; ++t) EXPECT_NEAR(split.share(t), 1.0 / 3.0, 1e-3);
}

TEST(WorkSplit, ASlowThreadKeepsAboutATenthOfAnEqualShareAndANewThreadCountStartsEqual) {
  WorkSplit split;
  split.end_pass(2);
  for (int update = 0; update < 20; ++update) run_passes(split, {1.0, 1e-6});
  // The floor 0.1 / 2, renormalised with the other share: the fixed point of
  // x = 0.05 / (0.5 (1 - x) + 0.55), x = 1.05 - sqrt(1.0025).
  EXPECT_NEAR(split.share(1), 0.048751, 1e-5);
  split.end_pass(3);
  for (int t = 0; t < 3; ++t) EXPECT_DOUBLE_EQ(split.share(t), 1.0 / 3.0);
  const auto [lo, hi] = split.range(1, 2, 10);  // a count it was not set up for: equal shares
  EXPECT_EQ(lo, 5);
  EXPECT_EQ(hi, 10);
}

TEST(WorkSplit, AThreadWithNoMeasurableTimeLeavesTheSharesAlone) {
  WorkSplit split;
  split.end_pass(2);
  run_passes(split, {1.0, 3.0});
  const double before = split.share(0);
  for (int pass = 0; pass < WorkSplit::passes_per_update; ++pass) {
    split.record(0, 1e-3);  // thread 1 records nothing
    split.end_pass(2);
  }
  EXPECT_DOUBLE_EQ(split.share(0), before);
}
