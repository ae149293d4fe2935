// Contiguous shares of a parallel loop sized by how fast each thread actually runs.
//
// Why: on a shared machine two cores of the same model do not run this code at the same speed
// (issue 14, measured at stop 21: the same one-thread bench read 7.7 M particle-steps/s on
// cpu0 and 11.4 M on cpu1 at the same time, while a pure FMA loop read the same on both; the
// slow core's caches are shared with work outside this machine). With equal static shares every
// parallel region waits for the slower core. Here each thread gets one contiguous range, as a
// static schedule would (so a sphere's data stays in one core's cache step after step), but the
// ranges are sized by the threads' measured speeds over the last passes.
//
// Results do not depend on the split: every item of the loops that use it is computed on its own
// and their reductions are max and logical or, so any split gives bit-identical results (tested:
// WorkSplit.*, and the thread-count determinism tests of the engine).
#pragma once

#include <array>
#include <cstdint>
#include <utility>

namespace dem {

class WorkSplit {
public:
  static constexpr int max_threads = 64;

  // Thread t's range of [0, n) when `threads` threads share the loop. The ranges of t = 0 ..
  // threads - 1 are contiguous, in order, and cover [0, n) exactly.
  std::pair<std::int64_t, std::int64_t> range(int t, int threads, std::int64_t n) const;

  // Thread t's busy time in this pass, s (called by each thread, on its own cache line).
  void record(int t, double seconds) { busy_[t].seconds += seconds; }

  // After the parallel region (one thread): every `passes_per_update` passes the shares move
  // halfway to those that would have made the threads finish together. A change of thread count
  // starts again from equal shares.
  void end_pass(int threads);

  // Share of thread t (for reports and tests).
  double share(int t) const { return boundary_[t + 1] - boundary_[t]; }

  static constexpr int passes_per_update = 32;

private:
  struct alignas(64) Busy {
    double seconds = 0.0;
  };
  void reset(int threads);

  int threads_ = 0;
  int passes_ = 0;
  std::array<double, max_threads + 1> boundary_{};  // cumulative shares, 0 .. 1
  std::array<Busy, max_threads> busy_{};
};

}  // namespace dem
