#ifndef FRODE_SOLVERS_TIMER_H_
#define FRODE_SOLVERS_TIMER_H_

#include <chrono>
#include <cstdint>

#if defined(__x86_64__) || defined(__i386__)
#include <x86intrin.h>
#define FRODE_TIMER_USES_TSC 1
#endif

namespace frode {

// The clock of the per-call timers (every f evaluation and history Sum/Append, ~10 per
// step). steady_clock costs ~26 ns a read on the virtual machines frode is measured on,
// which was a quarter of an ABM + fft step; the invariant time-stamp counter costs ~10 ns.
// Its rate is calibrated once per process against steady_clock (200 us, ~0.5% accuracy,
// enough for the SolverStats shares). Other architectures use steady_clock directly.
class CallClock {
 public:
  static std::uint64_t Now() {
#ifdef FRODE_TIMER_USES_TSC
    return __rdtsc();
#else
    return static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count());
#endif
  }
  static double SecondsPerTick() {
    static const double seconds_per_tick = Calibrate();
    return seconds_per_tick;
  }

 private:
  static double Calibrate() {
#ifdef FRODE_TIMER_USES_TSC
    const auto t0 = std::chrono::steady_clock::now();
    const std::uint64_t c0 = __rdtsc();
    auto t1 = t0;
    while (t1 - t0 < std::chrono::microseconds(200)) t1 = std::chrono::steady_clock::now();
    const std::uint64_t c1 = __rdtsc();
    const double seconds = std::chrono::duration<double>(t1 - t0).count();
    return c1 > c0 ? seconds / static_cast<double>(c1 - c0) : 0.0;
#else
    return std::chrono::duration<double>(std::chrono::steady_clock::duration(1)).count();
#endif
  }
};

// Adds the wall time of its scope, times `weight`, to *accumulator (seconds); weight 0
// reads no clock (a call CallSampler below leaves untimed).
class ScopedTimer {
 public:
  explicit ScopedTimer(double* accumulator, double weight = 1.0)
      : accumulator_(accumulator), weight_(weight), start_(weight > 0.0 ? CallClock::Now() : 0) {}
  ~ScopedTimer() {
    if (weight_ == 0.0) return;
    const std::uint64_t ticks = CallClock::Now() - start_;  // before a first-use calibration
    *accumulator_ += weight_ * static_cast<double>(ticks) * CallClock::SecondsPerTick();
  }
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;

 private:
  double* accumulator_;
  double weight_;
  std::uint64_t start_;
};

// Which calls of one kind are timed, for the cheap calls made at every step (f, the
// history's Sum): the two clock reads of a timed call cost ~20 ns, ~15 % of a cold ABM +
// fft solve at 2^16 with 4 such calls a step. The first kAlwaysTimed calls are all timed;
// after them each call is timed with probability 1/kSampleEvery and its time counted
// kSampleEvery times (Horvitz-Thompson: the sum is an unbiased estimate of the total). The
// choice comes from a xorshift stream, not a stride, so that a cost with a period (the fft
// history's near-diagonal sums, period r) cannot alias with it; its fixed seed makes the
// same calls timed in every run. For 10^5 calls of equal cost the estimate's relative
// standard deviation is sqrt((kSampleEvery - 1) / calls), ~0.8 %.
class CallSampler {
 public:
  static constexpr std::uint64_t kAlwaysTimed = 1024;
  static constexpr std::uint64_t kSampleEvery = 8;  // a power of two

  // The weight of the next call's time: 0 (not timed), 1 or kSampleEvery.
  double NextWeight() {
    if (calls_ < kAlwaysTimed) {
      ++calls_;
      return 1.0;
    }
    state_ ^= state_ << 13;
    state_ ^= state_ >> 7;
    state_ ^= state_ << 17;
    return (state_ >> 32) % kSampleEvery == 0 ? static_cast<double>(kSampleEvery) : 0.0;
  }

 private:
  std::uint64_t calls_ = 0;
  std::uint64_t state_ = 0x9e3779b97f4a7c15u;
};

}  // namespace frode

#endif  // FRODE_SOLVERS_TIMER_H_
