#include "frode/solvers/fft/real_fft.h"

#include <fftw3.h>
#include <pthread.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <mutex>
#include <new>
#include <set>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

namespace frode::fft {
namespace {

// The one planner lock. A namespace-scope std::mutex is constant-initialised and has a
// trivial destructor, so it is usable at any point of static initialisation and
// destruction, whichever object's destructor frees a plan last.
constinit std::mutex planner_mutex;
// Guarded by planner_mutex. Plans alive outside the cache (RealFftPlan objects) and
// whether the cache has been destroyed: FFTW's memory is released (fftw_cleanup, after
// which no earlier plan may be used) only once both say nothing is left.
constinit std::size_t owned_plans = 0;
constinit bool cache_destroyed = false;

// Plans are made with FFTW_ESTIMATE. FFTW_MEASURE would save ~20-30% per transform, but
// measuring took 0.1-2.5 s per length already at 2^6..2^13 on the 2-core test machine
// (and 36-48 s at 2^20), paid again by every process: far more than a whole solve costs.
// In place, the input may be destroyed (it is overwritten by the output anyway).
unsigned PlannerFlags(Placement placement) {
  return placement == Placement::kInPlace ? FFTW_ESTIMATE | FFTW_DESTROY_INPUT : FFTW_ESTIMATE;
}

fftw_complex* AsComplex(double* p) { return reinterpret_cast<fftw_complex*>(p); }

// The build's wisdom files, ';'-separated (real_fft.h): set by cmake/FrodeFftwWisdom.cmake.
#ifndef FRODE_FFTW_WISDOM_FILES
#define FRODE_FFTW_WISDOM_FILES ""
#endif

// Guarded by planner_mutex: whether the first plan has tried the default wisdom.
constinit bool default_wisdom_tried = false;

// fftw_import_wisdom_from_filename's result, planner_mutex held. FFTW restores the wisdom
// it had when a file does not parse (its planner's import keeps a copy of the table).
bool ImportWisdomLocked(const std::string& path) {
  return !path.empty() && fftw_import_wisdom_from_filename(path.c_str()) != 0;
}

// Imports the first valid file of $FRODE_FFTW_WISDOM or the build's list, once per
// process, before the first plan (planner_mutex held). Failures are silent by design: a
// process without wisdom plans exactly as before, only slower.
void ImportDefaultWisdomOnce() {
  if (default_wisdom_tried) return;
  default_wisdom_tried = true;
  if (const char* chosen = std::getenv("FRODE_FFTW_WISDOM")) {
    ImportWisdomLocked(chosen);
    return;
  }
  const std::string files = FRODE_FFTW_WISDOM_FILES;
  for (std::size_t begin = 0; begin <= files.size();) {
    const std::size_t end = std::min(files.find(';', begin), files.size());
    if (ImportWisdomLocked(files.substr(begin, end - begin))) return;
    begin = end + 1;
  }
}

void ReleaseFftwIfUnused() {  // planner_mutex held
  if (cache_destroyed && owned_plans == 0) fftw_cleanup();
}

class PlanCache;
class BackgroundPlanner;
// The cache and the background planner while they exist, for the fork handlers (ForkGuard).
constinit std::atomic<PlanCache*> live_cache{nullptr};
constinit std::atomic<BackgroundPlanner*> live_background{nullptr};
void RegisterForkHandlers();

// Map from (length, placement) to its plan; destroyed at exit, with every plan in it.
class PlanCache {
 public:
  ~PlanCache() {
    live_cache = nullptr;
    // The plans' destructors take the lock themselves.
    plans_.clear();
    std::lock_guard<std::mutex> lock(planner_mutex);
    cache_destroyed = true;
    ReleaseFftwIfUnused();
  }

  bool Has(std::size_t length, Placement placement) {
    std::lock_guard<std::mutex> lock(lookup_mutex_);
    return plans_.count({length, placement}) != 0;
  }

  const RealFftPlan& Get(std::size_t length, Placement placement) {
    const Key key{length, placement};
    std::unique_lock<std::mutex> lock(lookup_mutex_);
    // A plan another thread is making is waited for, not made twice: with a background
    // planner (PlanInBackground) working through the same lengths, each is planned once.
    for (;;) {
      const auto it = plans_.find(key);
      if (it != plans_.end()) return it->second;
      if (in_flight_.count(key) == 0) break;
      planned_.wait(lock);
    }
    in_flight_.insert(key);
    lock.unlock();
    // Planned outside lookup_mutex_ (the plan takes the planner lock), then inserted.
    try {
      RealFftPlan plan(length, placement);
      lock.lock();
      in_flight_.erase(key);
      const RealFftPlan& cached = plans_.try_emplace(key, std::move(plan)).first->second;
      planned_.notify_all();
      return cached;
    } catch (...) {
      if (!lock.owns_lock()) lock.lock();
      in_flight_.erase(key);
      planned_.notify_all();  // a waiter plans it itself (and fails the same way)
      throw;
    }
  }

 private:
  friend class ForkGuard;
  using Key = std::pair<std::size_t, Placement>;
  std::mutex lookup_mutex_;
  std::condition_variable planned_;
  std::map<Key, RealFftPlan> plans_;
  std::set<Key> in_flight_;  // being planned by some thread, lookup_mutex_ held to change
};

std::size_t AlignedBytes(std::size_t count) {
  if (count > std::numeric_limits<std::size_t>::max() / sizeof(double) - kAlignment)
    throw std::bad_alloc();
  return (sizeof(double) * count + kAlignment - 1) / kAlignment * kAlignment;
}

// kAlignment-aligned doubles, uninitialised.
class UntouchedArray {
 public:
  explicit UntouchedArray(std::size_t count) {
    if (count == 0) return;
    data_ = static_cast<double*>(std::aligned_alloc(kAlignment, AlignedBytes(count)));
    if (!data_) throw std::bad_alloc();
  }
  ~UntouchedArray() { std::free(data_); }
  UntouchedArray(const UntouchedArray&) = delete;
  UntouchedArray& operator=(const UntouchedArray&) = delete;
  double* get() const { return data_; }

 private:
  double* data_ = nullptr;
};

// The cache exists from the first plan of any kind on (so that its destructor, which
// releases FFTW's memory, runs at exit after every plan made before it is gone).
PlanCache& Cache() {
  static PlanCache& cache = *[] {
    static PlanCache made;
    live_cache = &made;
    RegisterForkHandlers();
    return &made;
  }();
  return cache;
}

// PlanInBackground's one thread. Made after the cache (Background() constructs the cache
// first), so destroyed before it: at exit the thread stops after its current length and is
// joined while the cache still exists.
class BackgroundPlanner {
 public:
  BackgroundPlanner();
  ~BackgroundPlanner();
  void Start(const std::vector<std::size_t>& lengths, Placement placement) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (started_) return;
    started_ = true;
    try {
      thread_ = std::thread([this, lengths, placement] {
        try {
          for (std::size_t length : lengths) {
            if (stop_) return;
            CachedRealFftPlan(length, placement);
          }
        } catch (...) {
          // The caller's own CachedRealFftPlan plans again and reports.
        }
      });
    } catch (const std::system_error&) {
    }
  }

 private:
  friend class ForkGuard;
  std::mutex mutex_;
  bool started_ = false;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// fork() while another thread plans would leave the child with the planner lock held by a
// thread it does not have, a length "in flight" nobody will finish, and a joinable planner
// thread that does not exist (its exit would wait on it forever): a Python
// multiprocessing pool forked next to a solve, say. The handlers (pthread_atfork) take
// every lock of this layer before the fork, in the order the code nests them (the
// background planner's, the cache's lookup lock once no plan is under way, the planner
// lock), so every plan made is in the cache and FFTW's planner state is whole; the parent
// then releases them, and the child also drops the background thread it does not have. A history object whose own planner
// thread was running (fft.h) belongs to a solve in a thread the child does not have; a
// fork from inside a solve's callbacks is not supported.
class ForkGuard {
 public:
  static void Register() {
    static const bool registered = pthread_atfork(&Prepare, &Parent, &Child) == 0;
    (void)registered;
  }

 private:
  // What Prepare locked, for the handlers after the fork (another thread may create the
  // background planner meanwhile; it then holds nothing to release).
  static inline PlanCache* locked_cache = nullptr;
  static inline BackgroundPlanner* locked_background = nullptr;

  static void Prepare() {
    locked_background = live_background.load();
    if (locked_background) locked_background->mutex_.lock();
    locked_cache = live_cache.load();
    if (locked_cache) {
      // Until every plan under way is in the cache: made on a thread the child will not
      // have, it would live only on that thread's stack there (never freed, and FFTW's
      // memory with it). No new one starts while the lookup lock is held.
      std::unique_lock<std::mutex> lookup(locked_cache->lookup_mutex_);
      locked_cache->planned_.wait(lookup, [] { return locked_cache->in_flight_.empty(); });
      lookup.release();
    }
    planner_mutex.lock();
  }
  static void Parent() {
    planner_mutex.unlock();
    if (locked_cache) locked_cache->lookup_mutex_.unlock();
    if (locked_background) locked_background->mutex_.unlock();
  }
  static void Child() {
    planner_mutex.unlock();
    if (PlanCache* c = locked_cache) {
      // Nothing was in flight (Prepare), so no thread waited on it; a fresh one all the same,
      // as the parent's threads' bookkeeping in it is not the child's.
      new (&c->planned_) std::condition_variable();
      c->lookup_mutex_.unlock();
    }
    if (BackgroundPlanner* b = locked_background) {
      // The handle of a thread the child does not have: dropped, never joined.
      new (&b->thread_) std::thread();
      b->started_ = false;
      b->stop_ = false;
      b->mutex_.unlock();
    }
  }
};

void RegisterForkHandlers() { ForkGuard::Register(); }

BackgroundPlanner::BackgroundPlanner() { live_background = this; }

BackgroundPlanner::~BackgroundPlanner() {
  live_background = nullptr;
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

BackgroundPlanner& Background() {
  Cache();
  static BackgroundPlanner planner;
  return planner;
}

// Both made when the library is loaded, not by the first thread that plans: a fork while
// another thread is inside a function-local static's initialisation would leave the child
// waiting forever on that initialisation's guard. Neither touches FFTW until a plan is made.
[[maybe_unused]] const bool made_at_load = (Background(), true);

}  // namespace

RealFftPlan::RealFftPlan(std::size_t length, Placement placement)
    : length_(length), placement_(placement) {
  if (length < 1 || length > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw std::invalid_argument("fft: transform length " + std::to_string(length) +
                                " out of range");
  Cache();
  // Planned on arrays of the alignment every caller's arrays have (CheckArrays). With
  // FFTW_ESTIMATE the planner never touches them, so they are neither zeroed nor written:
  // their pages are never faulted in, and planning adds nothing to the resident memory.
  const std::size_t complex_doubles = 2 * (length / 2 + 1);
  const UntouchedArray in(complex_doubles);
  const UntouchedArray out(placement == Placement::kInPlace ? 0 : complex_doubles);
  double* real = in.get();
  double* spectrum = placement == Placement::kInPlace ? in.get() : out.get();
  const int n = static_cast<int>(length);
  const unsigned flags = PlannerFlags(placement);
  std::lock_guard<std::mutex> lock(planner_mutex);
  ImportDefaultWisdomOnce();
  fftw_plan forward = fftw_plan_dft_r2c_1d(n, real, AsComplex(spectrum), flags);
  fftw_plan backward = fftw_plan_dft_c2r_1d(n, AsComplex(spectrum), real, flags);
  if (!forward || !backward) {
    if (forward) fftw_destroy_plan(forward);
    if (backward) fftw_destroy_plan(backward);
    throw std::bad_alloc();
  }
  forward_ = forward;
  backward_ = backward;
  ++owned_plans;
}

RealFftPlan::RealFftPlan(RealFftPlan&& other) noexcept
    : length_(other.length_),
      placement_(other.placement_),
      forward_(std::exchange(other.forward_, nullptr)),
      backward_(std::exchange(other.backward_, nullptr)) {}

RealFftPlan::~RealFftPlan() {
  if (!forward_) return;  // moved from
  std::lock_guard<std::mutex> lock(planner_mutex);
  fftw_destroy_plan(static_cast<fftw_plan>(forward_));
  fftw_destroy_plan(static_cast<fftw_plan>(backward_));
  --owned_plans;
  ReleaseFftwIfUnused();
}

void RealFftPlan::CheckArrays(const double* in, const double* out) const {
  const bool in_place = in == out;
  if (in_place != (placement_ == Placement::kInPlace))
    throw std::logic_error(std::string("fft: a plan made ") +
                           (in_place ? "out of place" : "in place") + " was executed " +
                           (in_place ? "in place" : "out of place"));
  if (fftw_alignment_of(const_cast<double*>(in)) != 0 ||
      fftw_alignment_of(const_cast<double*>(out)) != 0)
    throw std::logic_error("fft: arrays must be aligned to " + std::to_string(kAlignment) +
                           " bytes");
}

void RealFftPlan::Forward(double* in, double* out) const {
  CheckArrays(in, out);
  fftw_execute_dft_r2c(static_cast<fftw_plan>(forward_), in, AsComplex(out));
}

void RealFftPlan::Backward(double* in, double* out) const {
  CheckArrays(in, out);
  fftw_execute_dft_c2r(static_cast<fftw_plan>(backward_), AsComplex(in), out);
}

const RealFftPlan& CachedRealFftPlan(std::size_t length, Placement placement) {
  {
    std::lock_guard<std::mutex> lock(planner_mutex);
    if (cache_destroyed)
      throw std::logic_error("fft: a plan was requested after the plan cache was destroyed "
                             "(from a static destructor)");
  }
  return Cache().Get(length, placement);
}

bool HasCachedRealFftPlan(std::size_t length, Placement placement) {
  {
    std::lock_guard<std::mutex> lock(planner_mutex);
    if (cache_destroyed) return false;
  }
  return Cache().Has(length, placement);
}

void PlanInBackground(const std::vector<std::size_t>& lengths, Placement placement) {
  Background().Start(lengths, placement);
}

bool ImportWisdom(const std::string& path) {
  std::lock_guard<std::mutex> lock(planner_mutex);
  return ImportWisdomLocked(path);
}

bool ExportWisdom(const std::string& path) {
  std::lock_guard<std::mutex> lock(planner_mutex);
  return fftw_export_wisdom_to_filename(path.c_str()) != 0;
}

void ForgetWisdom() {
  std::lock_guard<std::mutex> lock(planner_mutex);
  default_wisdom_tried = true;  // a forgotten default stays forgotten
  fftw_forget_wisdom();
}

std::size_t PlanBytes(std::size_t length) {
  constexpr std::size_t kBytesPerPoint = 20;
  constexpr std::size_t kBytesPerLength = 32 * 1024;
  return kBytesPerPoint * length + kBytesPerLength;
}

AlignedDoubles::AlignedDoubles(std::size_t count) : size_(count) {
  if (count == 0) return;
  const std::size_t bytes = AlignedBytes(count);
  data_ = static_cast<double*>(std::aligned_alloc(kAlignment, bytes));
  if (!data_) throw std::bad_alloc();
  std::memset(data_, 0, bytes);
}

AlignedDoubles::~AlignedDoubles() { std::free(data_); }

AlignedDoubles::AlignedDoubles(AlignedDoubles&& other) noexcept
    : data_(std::exchange(other.data_, nullptr)), size_(std::exchange(other.size_, 0)) {}

AlignedDoubles& AlignedDoubles::operator=(AlignedDoubles&& other) noexcept {
  std::swap(data_, other.data_);
  std::swap(size_, other.size_);
  return *this;
}

}  // namespace frode::fft
