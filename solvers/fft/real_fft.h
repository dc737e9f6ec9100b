#ifndef FRODE_SOLVERS_FFT_REAL_FFT_H_
#define FRODE_SOLVERS_FFT_REAL_FFT_H_

#include <cstddef>
#include <string>
#include <vector>

namespace frode::fft {

// frode's one owner of FFTW (internal; not installed). Every FFTW plan in the process is
// made, destroyed and finally cleaned up here, under one planner lock: FFTW's planner
// (plan creation and destruction, fftw_cleanup) is not thread-safe, while executing an
// existing plan on new arrays is (FFTW manual, "Thread safety"), so solves on several
// threads share plans freely. No other file includes <fftw3.h>.
//
// Transforms are real-to-complex (r2c) and complex-to-real (c2r) of one length n, on
// double arrays: a complex array of n/2 + 1 bins is interleaved (re, im) doubles. c2r is
// unnormalised (c2r(r2c(x)) = n x) and destroys its input, as FFTW's c2r does.
//
// Arrays passed to Forward/Backward must be aligned to kAlignment bytes (FFTW's new-array
// execute needs the alignment the plan was made with; Allocate returns such arrays, and
// so does any 64-byte aligned storage).

inline constexpr std::size_t kAlignment = 64;

enum class Placement {
  kInPlace,     // r2c: out == in, holding 2 (n/2 + 1) doubles
  kOutOfPlace,  // in and out distinct
};

// A planned r2c + c2r pair for one length and placement (FFTW_ESTIMATE: deterministic,
// so the same inputs give the same bits in every process).
class RealFftPlan {
 public:
  RealFftPlan(std::size_t length, Placement placement);  // takes the planner lock
  ~RealFftPlan();                                        // takes the planner lock
  RealFftPlan(RealFftPlan&& other) noexcept;
  RealFftPlan& operator=(RealFftPlan&&) = delete;
  RealFftPlan(const RealFftPlan&) = delete;
  RealFftPlan& operator=(const RealFftPlan&) = delete;

  std::size_t length() const { return length_; }
  Placement placement() const { return placement_; }

  // r2c: n doubles in, n/2 + 1 interleaved complex out. Throws std::logic_error on a
  // misaligned array or on a placement that is not the plan's (both caller bugs).
  void Forward(double* in, double* out) const;
  // c2r: n/2 + 1 interleaved complex in (destroyed), n doubles out.
  void Backward(double* in, double* out) const;

 private:
  void CheckArrays(const double* in, const double* out) const;

  std::size_t length_;
  Placement placement_;
  void* forward_ = nullptr;   // fftw_plan
  void* backward_ = nullptr;  // fftw_plan
};

// The process-wide plan of a length and placement, made on first use and kept until the
// process exits, when every cached plan is destroyed and FFTW's own memory released
// (fftw_cleanup), so LeakSanitizer and valgrind see nothing. Thread-safe; the reference
// stays valid until exit. Requesting a plan from a static destructor after the cache is
// gone throws std::logic_error.
//
// Worth it for lengths that repeat (the history's 2L per block size, reused by every later
// solve, convergence study and tuning loop: the first plan of a length costs 2-40 ms even
// with FFTW_ESTIMATE); lengths used once should be RealFftPlan objects that free their
// plan memory when done.
const RealFftPlan& CachedRealFftPlan(std::size_t length, Placement placement);

// Whether CachedRealFftPlan already holds this plan (so that asking for it plans nothing).
bool HasCachedRealFftPlan(std::size_t length, Placement placement);

// Once per process (later calls do nothing): makes the cached plans of `lengths`, in order,
// on a background thread, and returns at once. The first plan of a process also imports
// the wisdom and sets up FFTW's planner (~3 ms), so a caller that knows transforms are
// coming can start this before the work that precedes them and find the planner ready.
// The thread is joined at exit, before the cache goes; failures are left to the caller's
// own CachedRealFftPlan, which plans again. No thread (and no error) if none can start.
void PlanInBackground(const std::vector<std::size_t>& lengths, Placement placement);

// FFTW wisdom: FFTW's record of which algorithm it chose for a transform, so that planning
// it again skips the search. The build writes the wisdom of the fft history's lengths
// (solvers/history/fft_wisdom.h) and the first plan of the process imports it, once;
// nothing in the library ever writes wisdom. The file the first plan imports is
// $FRODE_FFTW_WISDOM when that variable is set (empty: none), otherwise the build tree's
// file, then the installed one (FRODE_FFTW_WISDOM_FILES at compile time). A missing,
// unreadable, corrupt or stale file (another FFTW version or configuration) is ignored
// silently: the plans are then searched as without wisdom, with the same result.

// Imports the wisdom in `path` into the process (under the planner lock). Returns false
// and keeps the wisdom the process had if the file is missing or not valid wisdom for this
// FFTW (FFTW checks its version and planner configuration in the file's header and
// restores its previous wisdom on any parse error).
bool ImportWisdom(const std::string& path);
// Writes all the process's wisdom to `path` (false on an I/O error). For the build's
// wisdom generator only.
bool ExportWisdom(const std::string& path);
// Forgets all the process's wisdom; plans made before stay valid (for the generator and
// tests).
void ForgetWisdom();

// Bytes FFTW holds for one r2c + c2r pair of this length (twiddle factors, planner tables),
// an allowance measured with mallinfo2 for FFTW_ESTIMATE: 8-20 bytes per point for
// n >= 2^12, up to ~45 for n = 2^9..2^11, and ~10-30 KB fixed for n <= 2^8.
std::size_t PlanBytes(std::size_t length);

// Zeroed storage of `count` doubles aligned to kAlignment (FFTW's allocator), freed on
// destruction.
class AlignedDoubles {
 public:
  AlignedDoubles() = default;
  explicit AlignedDoubles(std::size_t count);
  ~AlignedDoubles();
  AlignedDoubles(AlignedDoubles&& other) noexcept;
  AlignedDoubles& operator=(AlignedDoubles&& other) noexcept;
  AlignedDoubles(const AlignedDoubles&) = delete;
  AlignedDoubles& operator=(const AlignedDoubles&) = delete;

  double* data() const { return data_; }
  std::size_t size() const { return size_; }

 private:
  double* data_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace frode::fft

#endif  // FRODE_SOLVERS_FFT_REAL_FFT_H_
