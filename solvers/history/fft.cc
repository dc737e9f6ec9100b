#include "frode/solvers/history/fft.h"

#include <sys/mman.h>

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <limits>
#include <mutex>
#include <new>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <thread>
#include <vector>

#include "frode/solvers/fft/real_fft.h"
#include "frode/solvers/memory.h"

namespace frode {
namespace {

// Components transformed together. Gathering a block of history from the column-major
// (dimension x capacity) storage reads `chunk` consecutive doubles of every column, so
// at least a cache line (8) and, when the work arrays stay small (kWorkBudgetDoubles),
// up to kMaxChunk for long contiguous reads at large dimension.
constexpr int kMinChunk = 8;
constexpr int kMaxChunk = 64;
constexpr std::size_t kWorkBudgetDoubles = std::size_t{1} << 20;  // 8 MiB

// Doubles per FFT work slot are rounded up to this, so every slot keeps the 64-byte
// alignment of slot 0 that the plans need (fft::kAlignment).
constexpr std::size_t kSlotAlignDoubles = fft::kAlignment / sizeof(double);

// A square of block size L whose output range is cut off by the capacity feeds only P
// outputs. Summing it directly costs K P L multiply-adds; the FFT (1 forward and K
// inverse transforms of length 2L) about 2.5 (1 + K) 2L log2(2L) flops, so small P goes
// direct. This matters for the last row: capacity 2^20 would otherwise pay transforms of
// length 2^21 for the single output n = 2^20.
bool SquareGoesDirect(std::size_t block, std::size_t outputs, int num_kernels) {
  const double k = std::max(1, num_kernels);
  const double log_length = std::log2(2.0 * static_cast<double>(block));
  return static_cast<double>(outputs) <= 2.0 * (1.0 + k) / k * log_length;
}

// Threads for large d (fft.h): the components of a square are independent, so they are
// split into contiguous ranges, one per thread, each with its own work arrays. A thread is
// started per square (~30 us); squares with fewer than kThreadedMinWork values (d x L) stay
// on the calling thread, so the start-up is below 2% of the square's transforms.
constexpr int kThreadedMinDimension = 1000;
constexpr std::size_t kThreadedMinWork = std::size_t{1} << 15;
constexpr int kMaxHistoryThreads = 8;

// Planning ahead without a missing plan pays from this many spectrum points on (fft.h).
constexpr std::size_t kPlanAheadMinPoints = std::size_t{1} << 15;

// std::thread::hardware_concurrency reads /sys (~20 us): once per process.
bool HasSecondCore() {
  static const bool second = std::thread::hardware_concurrency() >= 2;
  return second;
}

int AutomaticThreads(int dimension) {
  if (dimension < kThreadedMinDimension) return 1;
  const int cores = static_cast<int>(std::thread::hardware_concurrency());
  return std::clamp(cores, 1, kMaxHistoryThreads);
}

std::size_t RoundUp(std::size_t value, std::size_t multiple) {
  return (value + multiple - 1) / multiple * multiple;
}

// Which block sizes exist for a capacity, and which of them need transforms. Shared by
// the estimator and the object, so the estimate is the allocation.
struct Layout {
  std::size_t base_block = 1;
  std::vector<std::size_t> blocks;  // r, 2r, 4r, ... <= capacity
  std::vector<bool> uses_fft;       // per block size
  std::size_t max_fft_block = 0;    // 0 when no block size uses transforms
  int chunk = 1;                    // components transformed together
  std::size_t slot = 0;             // doubles per work slot
  std::size_t spectrum_doubles = 0; // per kernel, over all FFT block sizes
  std::size_t plan_bytes = 0;       // FFTW's plans of the FFT block sizes (fft::PlanBytes)
  std::size_t ring = 1;             // columns of the future-contribution ring
  bool split_top = false;           // the top block's square is summed in halves (below)
  std::size_t stored = 1;           // columns of the input ring: g_j lives in j % stored
  bool shared = false;              // one kernel: its future lives in the input ring (below)
  std::size_t side = 0;             // shared and split: columns of outputs [L_top, C + 1)
  int threads = 1;                  // work-array pairs, one per thread
};

// The top block size L_top has a single square, at m = L_top, feeding the outputs
// [L_top, C + 1); when it is summed directly it is the one read of all of [0, L_top), and
// keeping L_top inputs for it would double the input ring. So it is split in halves, each
// added to those outputs when it is complete: the older half [0, L_top/2) at m = L_top/2,
// the newer one at m = L_top. After the Append at m the future ring holds the outputs
// [m, m + ring - 1], so the older half's outputs exist then iff L_top/2 + ring - 1 >= C.
// With ring = floor((C+1)/2) + 1 and C = L_top + P - 1 that is floor(P/2) >= P - 1, i.e.
// P <= 2: capacities r 2^k and r 2^k + 1 (N steps with capacity N or N + 1), the ones whose
// top square goes direct anyway. Only the sums of those P outputs change, in the last bits
// (two partial sums instead of one).
bool SplitsTopSquare(const Layout& layout, std::size_t capacity) {
  if (layout.blocks.size() < 2 || layout.uses_fft.back()) return false;
  return layout.blocks.back() / 2 + layout.ring - 1 >= capacity;
}

// Columns of the input ring. Every read of the inputs is a run [a, s) that ends at the
// newest input g_{s-1}: the square at m = s reads [s - L, s), a split top square's half
// [s - L_top/2, s), the near-diagonal part of Sum at n = s reads [s - s % r, s). A ring of
// R columns overwrites g_j only with g_{j+R}, so it holds [s - R, s) intact and every run
// of length <= R is read correctly: R = the longest run (the largest block read, at least
// r) suffices, and nothing shorter would (the largest square reads R inputs at once). R
// is a power of two and a multiple of r and of every block L read, and every run starts
// at a multiple of its own length (m - L is a multiple of L; s - s % r of r), so a run
// never wraps around the ring: the direct parts stay matrix-vector products on contiguous
// columns and the FFT gathers read columns in order. Below the first block (C < r) the
// C + 1 inputs are all kept (j % (C + 1) = j).
std::size_t StoredColumns(const Layout& layout, std::size_t capacity) {
  std::size_t longest = layout.base_block;
  if (!layout.blocks.empty())
    longest = std::max(longest, layout.blocks.back() / (layout.split_top ? 2 : 1));
  return std::min(capacity + 1, longest);
}

// One ring for the inputs and the future contributions (one kernel). g_j lives from its
// Append to its last read, the contributions to output n from the first square that feeds
// n to the Sum at n; with both in one array of G = stored columns (g_j in column j % G,
// output n in column n % G) no column is ever needed by both at once: a walk over the
// block schedule (bench/fft_ring_liveness.py; every capacity up to 300 and 2^k - 1 .. 2^k
// + 1 to 4097, base blocks 1 .. 32) finds no pair whose lives overlap, only pairs where the
// input's last read is the square that first writes the output. That square reads its
// inputs (per component chunk) before it writes, and assigns the outputs it writes first
// (ClaimOutputs). The split top square's P <= 2 outputs [L_top, C + 1) are the exception
// (they are pending while the whole ring turns over): they have columns of their own.
// With K >= 2 kernels the others' futures would still need rings of their own; only K = 1
// (the product-integration, L1 and flmm schemes) shares, which halves its memory. A scalar
// history does not: the owner index per column (OwnerBytes) costs what its ring saves.
bool SharesTheInputRing(int dimension, int num_kernels) {
  return num_kernels == 1 && dimension >= 2;
}

Layout MakeLayout(int dimension, std::size_t capacity, int num_kernels, std::size_t base_block,
                  int threads, bool share_input_ring = true) {
  Layout layout;
  layout.base_block = base_block;
  layout.threads = threads > 0 ? threads : AutomaticThreads(dimension);
  for (std::size_t block = base_block; block <= capacity; block *= 2) {
    // The first square of a block size (outputs from n = L) feeds the most outputs:
    // min(L, capacity + 1 - L); later ones are full or cut off further.
    const std::size_t widest = std::min(block, capacity + 1 - block);
    const bool fft = !SquareGoesDirect(block, widest, num_kernels);
    layout.blocks.push_back(block);
    layout.uses_fft.push_back(fft);
    if (fft) {
      layout.max_fft_block = block;
      layout.spectrum_doubles += 2 * (block + 1);
      layout.plan_bytes += fft::PlanBytes(2 * block);
    }
  }
  // A square completed at step m feeds outputs [m, m + P) with P <= min(m, capacity+1-m),
  // so at any time the outputs with pending contributions span at most (capacity+1)/2
  // columns: a ring of that many plus the one being retired replaces capacity+1 columns.
  layout.ring = (capacity + 1) / 2 + 1;
  layout.split_top = SplitsTopSquare(layout, capacity);
  layout.stored = StoredColumns(layout, capacity);
  layout.shared = share_input_ring && SharesTheInputRing(dimension, num_kernels);
  if (layout.shared && layout.split_top) layout.side = capacity + 1 - layout.blocks.back();
  if (layout.max_fft_block > 0)
    layout.slot = RoundUp(2 * layout.max_fft_block + 2, kSlotAlignDoubles);
  const std::size_t affordable = layout.slot > 0 ? kWorkBudgetDoubles / (2 * layout.slot) : 0;
  layout.chunk = static_cast<int>(std::min<std::size_t>(
      static_cast<std::size_t>(dimension),
      std::clamp<std::size_t>(affordable, kMinChunk, kMaxChunk)));
  return layout;
}

std::size_t LayoutBytes(const Layout& layout, int dimension, std::size_t capacity,
                        int num_kernels) {
  const std::size_t d = static_cast<std::size_t>(dimension);
  const std::size_t k = static_cast<std::size_t>(num_kernels);
  const std::size_t futures = layout.shared ? d * layout.side : k * d * layout.ring;
  const std::size_t doubles = d * layout.stored           // input ring
                              + futures                   // future contributions
                              + k * (capacity + 1)        // reversed lag weights
                              + k * layout.spectrum_doubles
                              + 2 * static_cast<std::size_t>(layout.threads) *
                                    static_cast<std::size_t>(layout.chunk) * layout.slot;
  return sizeof(double) * doubles;
}

// Which output a column of the shared ring holds (OwnerBytes: one index per column).
std::size_t OwnerBytes(const Layout& layout) {
  return layout.shared ? sizeof(std::size_t) * layout.stored : 0;
}

// The arrays carved out of the arena (below): stored g, per kernel the ring and the reversed
// lags, two work arrays per thread, per FFT block size one spectrum per kernel.
std::size_t ArenaArrays(const Layout& layout, int num_kernels) {
  const std::size_t k = static_cast<std::size_t>(num_kernels);
  const std::size_t futures = layout.shared ? (layout.side > 0 ? 1 : 0) : k;
  return 1 + futures + k + 2 * static_cast<std::size_t>(layout.threads) +
         layout.blocks.size() * k;
}

// Zero-initialised, 64-byte aligned storage for the big arrays. Large ones come straight
// from mmap: anonymous pages are zero without a memset pass and are faulted in only when
// first written, and on Linux they are marked for transparent huge pages, which cuts the
// page faults by a factor of 512. On this project's VMs a fault costs 5-20 us (the trap,
// not the page: MAP_POPULATE fills 4 KiB pages at ~1 us each, a 2 MiB huge page is cleared
// in ~0.15 ms), so the size is rounded up to whole huge pages: the tail of the last one
// would otherwise be faulted in 4 KiB at a time (~390 faults for the 2^16-step arena).
class ZeroedArray {
 public:
  // The bytes an array of `bytes` holds once touched: from kMmapBytes on, whole huge pages.
  static std::size_t HeldBytes(std::size_t bytes) {
    return bytes >= kMmapBytes ? RoundUp(bytes, kHugePage) : bytes;
  }

  ZeroedArray() = default;
  explicit ZeroedArray(std::size_t count) : count_(count) {
    if (count == 0) return;
    const std::size_t bytes = sizeof(double) * count;
    if (bytes >= kMmapBytes) {
      // One huge page more than held, for aligning the start.
      mapped_bytes_ = HeldBytes(bytes) + kHugePage;
      void* p = mmap(nullptr, mapped_bytes_, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS,
                     -1, 0);
      if (p == MAP_FAILED) throw std::bad_alloc();
      mapped_ = p;
      const auto start = (reinterpret_cast<std::uintptr_t>(p) + kHugePage - 1) & ~(kHugePage - 1);
      data_ = reinterpret_cast<double*>(start);
      AdviseHugePages(data_, HeldBytes(bytes));  // whole huge pages: the advice covers all
    } else {
      void* p = nullptr;
      if (posix_memalign(&p, 64, bytes) != 0) throw std::bad_alloc();
      std::memset(p, 0, bytes);
      data_ = static_cast<double*>(p);
    }
  }
  ~ZeroedArray() { Release(); }
  ZeroedArray(ZeroedArray&& other) noexcept { *this = std::move(other); }
  ZeroedArray& operator=(ZeroedArray&& other) noexcept {
    std::swap(data_, other.data_);
    std::swap(count_, other.count_);
    std::swap(mapped_, other.mapped_);
    std::swap(mapped_bytes_, other.mapped_bytes_);
    return *this;
  }
  double* data() const { return data_; }
  std::size_t size() const { return count_; }

 private:
  static constexpr std::size_t kMmapBytes = std::size_t{1} << 21;
  static constexpr std::size_t kHugePage = std::size_t{1} << 21;
  void Release() {
    if (mapped_) {
      munmap(mapped_, mapped_bytes_);
    } else {
      std::free(data_);
    }
    data_ = nullptr;
    mapped_ = nullptr;
  }
  double* data_ = nullptr;
  std::size_t count_ = 0;
  void* mapped_ = nullptr;
  std::size_t mapped_bytes_ = 0;
};

// A view of `count` doubles inside the strategy's arena (below).
class ArraySpan {
 public:
  ArraySpan() = default;
  ArraySpan(double* data, std::size_t count) : data_(data), count_(count) {}
  double* data() const { return data_; }
  std::size_t size() const { return count_; }

 private:
  double* data_ = nullptr;
  std::size_t count_ = 0;
};

// All of a strategy's arrays are carved out of one ZeroedArray, each starting on a 64-byte
// boundary. One allocation instead of one per array: from 2 MiB on it is one mmap with huge
// pages, so the ~3.5 MiB of a 2^16-step scalar history is first touched in two huge-page
// faults instead of ~900 page faults plus a memset pass, which took ~15% of a fresh
// `frode solve` process (docs/performance.md, "First solve of a process").
class Arena {
 public:
  // LayoutBytes' doubles plus the alignment padding of at most `arrays` arrays.
  static std::size_t Doubles(std::size_t doubles, std::size_t arrays) {
    return doubles + arrays * (kSlotAlignDoubles - 1);
  }
  // What an arena of these arrays holds once touched (the memory estimate).
  static std::size_t HeldBytes(std::size_t doubles, std::size_t arrays) {
    return ZeroedArray::HeldBytes(sizeof(double) * Doubles(doubles, arrays));
  }

  Arena(std::size_t doubles, std::size_t arrays) : block_(Doubles(doubles, arrays)) {}
  ArraySpan Take(std::size_t count) {
    const std::size_t start = used_;
    used_ += RoundUp(count, kSlotAlignDoubles);
    if (used_ > block_.size()) throw std::logic_error("fft history: arena too small");
    return {block_.data() + start, count};
  }

 private:
  ZeroedArray block_;
  std::size_t used_ = 0;
};

// One block size L: its transforms of length 2L and the spectrum of each kernel's lag
// weights 1..2L-1 (scaled by 1/(2L), FFTW's inverse being unnormalised).
struct Level {
  std::size_t block = 0;
  bool uses_fft = false;
  const fft::RealFftPlan* plan = nullptr;  // length 2L, in place, from the process-wide cache
  std::vector<ArraySpan> spectra;  // per kernel, L + 1 complex bins interleaved (re, im)
};

using ConstVectorMap = Eigen::Map<const Eigen::VectorXd>;

class FftHistoryConvolution final : public HistoryConvolution {
 public:
  FftHistoryConvolution(const HistorySetup& setup, const FftHistoryOptions& options)
      : dimension_(setup.dimension),
        capacity_(setup.capacity),
        num_kernels_(static_cast<int>(setup.kernels.size())),
        layout_(MakeLayout(setup.dimension, setup.capacity, num_kernels_, options.base_block,
                           options.threads, options.share_input_ring)),
        arena_(LayoutBytes(layout_, dimension_, capacity_, num_kernels_) / sizeof(double),
               ArenaArrays(layout_, num_kernels_)) {
    const std::size_t d = static_cast<std::size_t>(dimension_);
    const std::size_t columns = capacity_ + 1;
    // Only the inputs still to be read (StoredColumns).
    stored_ = arena_.Take(d * layout_.stored);
    future_.resize(num_kernels_);
    reversed_lag_.resize(num_kernels_);
    if (layout_.shared) {
      if (layout_.side > 0) side_ = arena_.Take(d * layout_.side);
      owner_.assign(layout_.stored, kNoOutput);
    }
    for (int k = 0; k < num_kernels_; ++k) {
      if (!layout_.shared) future_[k] = arena_.Take(d * layout_.ring);
      // lag[n - j] = rev[capacity - n + j]: the weights of one output are a contiguous
      // segment, so the direct parts are matrix-vector products.
      reversed_lag_[k] = arena_.Take(columns);
      const std::vector<double>& lag = setup.kernels[k].lag;
      double* rev = reversed_lag_[k].data();
      for (std::size_t i = 0; i <= capacity_; ++i) rev[i] = lag[capacity_ - i];
    }
    if (layout_.max_fft_block > 0) {
      work_.resize(layout_.threads);
      for (Work& w : work_) {
        w.x = arena_.Take(static_cast<std::size_t>(layout_.chunk) * layout_.slot);
        w.y = arena_.Take(static_cast<std::size_t>(layout_.chunk) * layout_.slot);
      }
    }
    levels_.resize(layout_.blocks.size());
    for (std::size_t l = 0; l < levels_.size(); ++l) {
      Level& level = levels_[l];
      level.block = layout_.blocks[l];
      level.uses_fft = layout_.uses_fft[l];
      if (!level.uses_fft) continue;
      level.spectra.resize(num_kernels_);
      for (ArraySpan& spectrum : level.spectra) spectrum = arena_.Take(2 * (level.block + 1));
    }
    if (PlansAhead(options.planning)) {
      StartPlanner();
    } else {
      PrepareEveryLevel();
    }
  }

  // A planner thread still at work is told to stop after its current level, and joined
  // before the arrays it writes go away.
  ~FftHistoryConvolution() override {
    if (!planner_.joinable()) return;
    {
      std::lock_guard<std::mutex> lock(planner_mutex_);
      stop_planning_ = true;
    }
    planner_.join();
  }

  void Append(const Eigen::Ref<const Eigen::VectorXd>& g) override {
    // Room for capacity + 1 values (see the constructor); a further one is a caller bug.
    // Throw, as direct does: Solve() turns it into an internal_error status that keeps the
    // steps computed, instead of a silently dropped value.
    if (size_ > capacity_)
      throw std::logic_error("fft history: Append beyond the capacity of " +
                             std::to_string(capacity_ + 1) + " entries");
    const std::size_t d = static_cast<std::size_t>(dimension_);
    double* column = stored_.data() + (size_ % layout_.stored) * d;
    if (d == 1) {
      column[0] = g[0];
    } else {
      Eigen::Map<Eigen::VectorXd>(column, dimension_) = g;
    }
    if (layout_.shared) {
      owner_[size_ % layout_.stored] = kNoOutput;  // the column holds g_n now
    } else {
      // Output n has been summed for the last time: its ring column starts collecting for
      // output n + ring.
      const std::size_t retired = (size_ % layout_.ring) * d;
      for (int k = 0; k < num_kernels_; ++k) std::fill_n(future_[k].data() + retired, d, 0.0);
    }
    const std::size_t m = ++size_;
    // The input block [m - L, m) of block size L = lowest set bit of m is complete when
    // m is an odd multiple of L; its square feeds outputs [m, m + L). Only one L per m.
    if (m > capacity_ || m % layout_.base_block != 0) return;
    const std::size_t block = m & (~m + 1);
    const std::size_t top = layout_.blocks.back();  // m >= r: there is a block
    if (layout_.split_top && m == top) {
      AddTopSquareHalf(top / 2);
      return;
    }
    // The older half first: the square of [0, m) may write its outputs over those inputs
    // in the shared ring. The two write different outputs, so the order changes no sum.
    if (layout_.split_top && 2 * m == top) AddTopSquareHalf(0);
    AddSquare(static_cast<std::size_t>(std::countr_zero(block / layout_.base_block)), m);
  }

  void Sum(int kernel, Eigen::Ref<Eigen::VectorXd> out) override {
    const std::size_t n = size_;
    if (n > capacity_)  // lag[n] does not exist: a caller bug
      throw std::logic_error("fft history: Sum beyond the capacity of " +
                             std::to_string(capacity_) + " lags");
    const std::size_t d = static_cast<std::size_t>(dimension_);
    const double* future = PendingColumn(kernel, n);  // nullptr: no square has fed n
    // Near-diagonal part: j from the start of n's base block to n - 1 (< r terms).
    // g[i] is g_{j0+i}: the run never wraps around the input ring (StoredColumns).
    const std::size_t j0 = n - n % layout_.base_block;
    const std::size_t count = n - j0;
    const double* rev = reversed_lag_[kernel].data() + (capacity_ - n + j0);
    const double* g = stored_.data() + (j0 % layout_.stored) * d;
    if (d == 1) {
      double sum = future ? future[0] : 0.0;
      for (std::size_t i = 0; i < count; ++i) sum += rev[i] * g[i];
      out[0] = sum;
      return;
    }
    if (future) {
      out = ConstVectorMap(future, dimension_);
    } else {
      out.setZero();
    }
    if (count > 0) {
      const auto columns = static_cast<Eigen::Index>(count);
      out.noalias() += Eigen::Map<const Eigen::MatrixXd>(g, dimension_, columns) *
                       ConstVectorMap(rev, columns);
    }
  }

  std::size_t size() const override { return size_; }
  int dimension() const override { return dimension_; }

  // From the arrays themselves (not from the layout formula).
  std::size_t AllocatedBytes() const {
    std::size_t doubles = stored_.size();
    for (const Work& w : work_) doubles += w.x.size() + w.y.size();
    for (const ArraySpan& f : future_) doubles += f.size();
    doubles += side_.size();
    for (const ArraySpan& r : reversed_lag_) doubles += r.size();
    for (const Level& level : levels_)
      for (const ArraySpan& spectrum : level.spectra) doubles += spectrum.size();
    return sizeof(double) * doubles + sizeof(std::size_t) * owner_.size();
  }

  bool planned_ahead() const { return planned_ahead_; }

 private:
  // Planning ahead (fft.h): automatically when a second core can take work worth a thread
  // off the first steps: a plan not in the process's cache yet, or spectra of at least
  // kPlanAheadMinPoints transform points (K sum 2L; ~1.5 ms of the solve thread at 2^16
  // steps, against ~50 us to start a thread).
  bool PlansAhead(FftPlanning planning) const {
    if (planning != FftPlanning::kAutomatic) return planning == FftPlanning::kAhead;
    bool missing = false;
    std::size_t points = 0;
    for (const Level& level : levels_) {
      if (!level.uses_fft) continue;
      points += 2 * level.block * static_cast<std::size_t>(num_kernels_);
      missing = missing || !fft::HasCachedRealFftPlan(2 * level.block, fft::Placement::kInPlace);
    }
    return (missing || points >= kPlanAheadMinPoints) && HasSecondCore();
  }

  // Without a planner thread: everything now, on the calling thread.
  void PrepareEveryLevel() {
    for (Level& level : levels_) PrepareLevel(level);
    levels_prepared_ = levels_.size();
    levels_seen_prepared_ = levels_.size();
  }

  // Its plan and each kernel's spectrum of the lags 1..2L-1 that every square of this size
  // uses (lags beyond the capacity never reach an output n <= capacity and are zero),
  // transformed in place in the spectrum's own aligned array. Reads only reversed_lag_
  // (lag[s] = rev[capacity - s]) and writes only this level, so the planner thread may run
  // it while the solve thread works on the levels before.
  void PrepareLevel(Level& level) const {
    if (!level.uses_fft) return;
    const std::size_t block = level.block;
    // Cached for the process: every later solve reuses the lengths (see fft.h).
    level.plan = &fft::CachedRealFftPlan(2 * block, fft::Placement::kInPlace);
    const double scale = 1.0 / static_cast<double>(2 * block);
    const std::size_t last_lag = std::min(2 * block - 1, capacity_);
    for (int k = 0; k < num_kernels_; ++k) {
      double* x = level.spectra[k].data();
      const double* rev = reversed_lag_[k].data();
      std::fill(x, x + 2 * block + 2, 0.0);
      for (std::size_t s = 1; s <= last_lag; ++s) x[s] = rev[capacity_ - s] * scale;
      level.plan->Forward(x, x);
    }
  }

  // The planner thread prepares the levels in order of need (block size L is first used
  // at step L), publishing each under planner_mutex_; the solve thread waits only for a
  // level it needs that is not ready (WaitUntilPrepared). A failure (FFTW out of memory)
  // is kept and thrown by the Append that needs the level. If no thread can be started,
  // everything is prepared here, as without planning ahead.
  void StartPlanner() {
    planned_ahead_ = true;
    try {
      planner_ = std::thread([this] { RunPlanner(); });
    } catch (const std::system_error&) {
      planned_ahead_ = false;
      PrepareEveryLevel();
    }
  }

  void RunPlanner() {
    for (std::size_t l = 0; l < levels_.size(); ++l) {
      {
        std::lock_guard<std::mutex> lock(planner_mutex_);
        if (stop_planning_) return;
      }
      std::exception_ptr failure;
      try {
        PrepareLevel(levels_[l]);
      } catch (...) {
        failure = std::current_exception();
      }
      {
        std::lock_guard<std::mutex> lock(planner_mutex_);
        if (failure) {
          planning_failure_ = failure;
        } else {
          levels_prepared_ = l + 1;
        }
      }
      level_prepared_.notify_one();
      if (failure) return;
    }
  }

  // Called by the solve thread before level `l`'s first transform.
  void WaitUntilPrepared(std::size_t l) {
    if (l < levels_seen_prepared_) return;
    std::unique_lock<std::mutex> lock(planner_mutex_);
    level_prepared_.wait(lock, [&] { return levels_prepared_ > l || planning_failure_; });
    if (levels_prepared_ <= l) std::rethrow_exception(planning_failure_);
    levels_seen_prepared_ = levels_prepared_;
  }

  static constexpr std::size_t kNoOutput = std::numeric_limits<std::size_t>::max();

  // Shared ring (Layout::shared): the split top square's outputs have columns aside.
  bool InSide(std::size_t n) const {
    return layout_.side > 0 && n >= capacity_ + 1 - layout_.side;
  }

  // The column collecting output n's contributions for `kernel`.
  double* FutureColumn(int kernel, std::size_t n) const {
    const std::size_t d = static_cast<std::size_t>(dimension_);
    if (!layout_.shared) return future_[kernel].data() + (n % layout_.ring) * d;
    if (InSide(n)) return side_.data() + (n - (capacity_ + 1 - layout_.side)) * d;
    return stored_.data() + (n % layout_.stored) * d;
  }

  // The same for a Sum, or nullptr when no square has fed output n (shared ring: its
  // column may still hold an input).
  const double* PendingColumn(int kernel, std::size_t n) const {
    if (layout_.shared && !InSide(n) && owner_[n % layout_.stored] != n) return nullptr;
    return FutureColumn(kernel, n);
  }

  // Before a square writes outputs [m, m + outputs): fresh_[t] says whether it is the
  // first to write output m + t, whose column in the shared ring then still holds an input
  // and is overwritten instead of added to (separate rings start each column at zero, and
  // so does every column aside).
  void ClaimOutputs(std::size_t m, std::size_t outputs) {
    fresh_.assign(outputs, 0);
    if (!layout_.shared) return;
    for (std::size_t t = 0; t < outputs; ++t) {
      const std::size_t n = m + t;
      if (InSide(n)) continue;
      std::size_t& owner = owner_[n % layout_.stored];
      if (owner != n) {
        fresh_[t] = 1;
        owner = n;
      }
    }
  }

  // Adds the square  inputs [m - L, m) x outputs [m, m + P)  to the future contributions,
  // P = min(L, capacity + 1 - m).
  void AddSquare(std::size_t l, std::size_t m) {
    const Level& level = levels_[l];
    const std::size_t block = level.block;
    const std::size_t begin = m - block;
    const std::size_t outputs = std::min(block, capacity_ + 1 - m);
    if (!level.uses_fft || SquareGoesDirect(block, outputs, num_kernels_)) {
      AddSquareDirectly(block, begin, m, outputs);
    } else {
      WaitUntilPrepared(l);
      AddSquareByFft(level, begin, m, outputs);
    }
  }

  // Half of the top square (Layout::split_top): inputs [begin, begin + L_top/2) x all its
  // outputs [L_top, C + 1), added at the Append that completes the half.
  void AddTopSquareHalf(std::size_t begin) {
    const std::size_t top = layout_.blocks.back();
    AddSquareDirectly(top / 2, begin, top, capacity_ + 1 - top);
  }

  // Inputs [begin, begin + block) x outputs [m, m + outputs).
  void AddSquareDirectly(std::size_t block, std::size_t begin, std::size_t m,
                         std::size_t outputs) {
    const std::size_t d = static_cast<std::size_t>(dimension_);
    const Eigen::Map<const Eigen::MatrixXd> inputs(stored_.data() + (begin % layout_.stored) * d,
                                                   dimension_, static_cast<Eigen::Index>(block));
    ClaimOutputs(m, outputs);
    // lag[n - j], j = begin..m-1, is rev[capacity - n + j].
    auto weights = [&](int k, std::size_t n) {
      return ConstVectorMap(reversed_lag_[k].data() + (capacity_ - n + begin),
                            static_cast<Eigen::Index>(block));
    };
    // In the shared ring an output's column may hold one of this square's own inputs
    // (output n and g_j with n - j = stored): then every output is formed before any is
    // written. The product into a zeroed vector is the same gemv as into a zeroed column.
    if (layout_.shared && !InSide(m) && m + outputs - 1 - begin >= layout_.stored) {
      Eigen::MatrixXd formed(dimension_, static_cast<Eigen::Index>(outputs));
      for (std::size_t t = 0; t < outputs; ++t)
        formed.col(static_cast<Eigen::Index>(t)).noalias() = inputs * weights(0, m + t);
      for (std::size_t t = 0; t < outputs; ++t) {
        Eigen::Map<Eigen::VectorXd> column(FutureColumn(0, m + t), dimension_);
        if (fresh_[t]) {
          column = formed.col(static_cast<Eigen::Index>(t));
        } else {
          column += formed.col(static_cast<Eigen::Index>(t));
        }
      }
      return;
    }
    for (int k = 0; k < num_kernels_; ++k) {
      for (std::size_t t = 0; t < outputs; ++t) {
        Eigen::Map<Eigen::VectorXd> column(FutureColumn(k, m + t), dimension_);
        if (fresh_[t]) column.setZero();
        column.noalias() += inputs * weights(k, m + t);
      }
    }
  }

  // The cyclic convolution of length 2L of x = (g_begin..g_{m-1}, 0..0) with
  // y = (0, lag[1], ..., lag[2L-1]) has, at index L + t (t < L),
  //   sum_{i<L} g_{begin+i} lag[L + t - i] = sum_{j in block} lag[m + t - j] g_j
  // without wrap-around (L + t - i lies in [t+1, t+L] subset of [1, 2L-1]): the
  // contribution of the block to output n = m + t.
  //
  // With several threads each takes a contiguous range of whole chunks: every component is
  // computed by the same operations in the same order whatever the thread count, so the
  // sums are bit-identical.
  void AddSquareByFft(const Level& level, std::size_t begin, std::size_t m, std::size_t outputs) {
    // Only the split top square feeds the outputs aside, and it goes direct.
    if (InSide(m + outputs - 1))
      throw std::logic_error("fft history: a transformed square reaches the outputs aside");
    ClaimOutputs(m, outputs);
    const std::size_t d = static_cast<std::size_t>(dimension_);
    const std::size_t chunk = static_cast<std::size_t>(layout_.chunk);
    const std::size_t chunks = (d + chunk - 1) / chunk;
    const std::size_t threads =
        d * level.block < kThreadedMinWork
            ? 1
            : std::min(static_cast<std::size_t>(layout_.threads), chunks);
    if (threads <= 1) {
      AddSquareComponents(level, begin, m, outputs, 0, d, work_[0]);
      return;
    }
    std::vector<std::thread> helpers;
    helpers.reserve(threads - 1);
    auto range_start = [&](std::size_t t) { return std::min(d, chunks * t / threads * chunk); };
    for (std::size_t t = 1; t < threads; ++t) {
      helpers.emplace_back([&, t] {
        AddSquareComponents(level, begin, m, outputs, range_start(t), range_start(t + 1),
                            work_[t]);
      });
    }
    AddSquareComponents(level, begin, m, outputs, 0, range_start(1), work_[0]);
    for (std::thread& helper : helpers) helper.join();
  }

  struct Work {
    ArraySpan x, y;  // chunk slots of `slot` doubles each
  };

  // AddSquareByFft for the components [c_begin, c_end) (whole chunks from c_begin).
  void AddSquareComponents(const Level& level, std::size_t begin, std::size_t m,
                           std::size_t outputs, std::size_t c_begin, std::size_t c_end,
                           Work& work) {
    const std::size_t block = level.block;
    const std::size_t bins = block + 1;
    const std::size_t slot = layout_.slot;
    const std::size_t d = static_cast<std::size_t>(dimension_);
    double* x = work.x.data();
    double* y = work.y.data();
    for (std::size_t c0 = c_begin; c0 < c_end; c0 += static_cast<std::size_t>(layout_.chunk)) {
      const std::size_t chunk = std::min(static_cast<std::size_t>(layout_.chunk), c_end - c0);
      // Gather component series c0..c0+chunk-1 of the block, zero-padded to 2L (the block
      // is contiguous in the input ring: StoredColumns).
      const double* inputs = stored_.data() + (begin % layout_.stored) * d;
      if (d == 1) {
        std::memcpy(x, inputs, sizeof(double) * block);
      } else {
        for (std::size_t i = 0; i < block; ++i) {
          const double* column = inputs + i * d + c0;
          for (std::size_t b = 0; b < chunk; ++b) x[b * slot + i] = column[b];
        }
      }
      for (std::size_t b = 0; b < chunk; ++b) {
        double* xb = x + b * slot;
        std::fill(xb + block, xb + 2 * block, 0.0);
        level.plan->Forward(xb, xb);
      }
      for (int k = 0; k < num_kernels_; ++k) {
        const double* w = level.spectra[k].data();
        for (std::size_t b = 0; b < chunk; ++b) {
          // Complex product bin by bin, in real arithmetic so that it vectorises
          // (std::complex's operator* carries C99 inf/nan recovery).
          const double* xs = x + b * slot;
          double* ys = y + b * slot;
          for (std::size_t f = 0; f < bins; ++f) {
            const double xr = xs[2 * f], xi = xs[2 * f + 1];
            const double wr = w[2 * f], wi = w[2 * f + 1];
            ys[2 * f] = xr * wr - xi * wi;
            ys[2 * f + 1] = xr * wi + xi * wr;
          }
          level.plan->Backward(ys, ys);
        }
        // Scatter-add outputs m..m+P-1 (ring column n % ring, component c0+b), in at most
        // two runs of consecutive columns; an output written first is assigned (ClaimOutputs:
        // its column in the shared ring still holds an input, read above).
        double* future = layout_.shared ? stored_.data() : future_[k].data();
        const std::size_t ring = layout_.shared ? layout_.stored : layout_.ring;
        const char* fresh = fresh_.data();
        for (std::size_t t0 = 0; t0 < outputs;) {
          const std::size_t column = (m + t0) % ring;
          const std::size_t run = std::min(outputs - t0, ring - column);
          if (d == 1) {
            const double* yb = y + block + t0;
            double* dst = future + column;
            // (A scalar history never shares the input ring: nothing is written first.)
            for (std::size_t t = 0; t < run; ++t) dst[t] += yb[t];
          } else {
            for (std::size_t t = 0; t < run; ++t) {
              double* dst = future + (column + t) * d + c0;
              const double* src = y + block + t0 + t;
              if (fresh[t0 + t]) {
                for (std::size_t b = 0; b < chunk; ++b) dst[b] = src[b * slot];
              } else {
                for (std::size_t b = 0; b < chunk; ++b) dst[b] += src[b * slot];
              }
            }
          }
          t0 += run;
        }
      }
    }
  }

  const int dimension_;
  const std::size_t capacity_;
  const int num_kernels_;
  const Layout layout_;
  Arena arena_;                           // owns every array below
  ArraySpan stored_;                      // d x layout_.stored, column j % stored is g_j
  std::vector<ArraySpan> future_;         // per kernel, d x ring: squares of H_n, n % ring
                                          // (none when shared: they live in stored_)
  ArraySpan side_;                        // shared and split: d x side, outputs [L_top, C+1)
  std::vector<std::size_t> owner_;        // shared: the output column c holds, or kNoOutput
  std::vector<char> fresh_;               // ClaimOutputs' answer for the square being added
  std::vector<ArraySpan> reversed_lag_;   // per kernel, capacity+1
  std::vector<Level> levels_;             // block sizes r, 2r, 4r, ...
  std::vector<Work> work_;                // one per thread (layout_.threads)
  std::size_t size_ = 0;

  // Planning ahead. planner_mutex_ guards levels_prepared_ (levels [0, n) have their plan
  // and spectra), stop_planning_ and planning_failure_ while the planner thread runs;
  // levels_seen_prepared_ is the solve thread's copy, so that a prepared level costs no lock.
  bool planned_ahead_ = false;
  std::mutex planner_mutex_;
  std::condition_variable level_prepared_;
  std::size_t levels_prepared_ = 0;
  bool stop_planning_ = false;
  std::exception_ptr planning_failure_;
  std::size_t levels_seen_prepared_ = 0;
  std::thread planner_;  // last: started when everything above exists
};

}  // namespace

std::unique_ptr<HistoryConvolution> CreateFftHistoryConvolution(const HistorySetup& setup,
                                                               std::string* error) {
  return CreateFftHistoryConvolution(setup, kFftHistoryDefaultBaseBlock, error);
}

std::unique_ptr<HistoryConvolution> CreateFftHistoryConvolution(const HistorySetup& setup,
                                                               std::size_t base_block,
                                                               std::string* error) {
  return CreateFftHistoryConvolution(setup, base_block, 0, error);
}

std::unique_ptr<HistoryConvolution> CreateFftHistoryConvolution(const HistorySetup& setup,
                                                               std::size_t base_block,
                                                               int threads, std::string* error) {
  FftHistoryOptions options;
  options.base_block = base_block;
  options.threads = threads;
  return CreateFftHistoryConvolution(setup, options, error);
}

std::unique_ptr<HistoryConvolution> CreateFftHistoryConvolution(const HistorySetup& setup,
                                                               const FftHistoryOptions& options,
                                                               std::string* error) {
  const std::size_t base_block = options.base_block;
  const int threads = options.threads;
  auto fail = [&](std::string message) -> std::unique_ptr<HistoryConvolution> {
    if (error) *error = std::move(message);
    return nullptr;
  };
  bool uniform = setup.mesh == nullptr || setup.mesh->is_uniform();
  for (const HistoryKernel& kernel : setup.kernels)
    if (kernel.lag.empty()) uniform = false;
  if (!uniform)
    return fail(
        "history strategy 'fft' needs a uniform mesh (Toeplitz lag weights); use --history "
        "direct or --history soe for a graded mesh");
  if (base_block == 0 || !std::has_single_bit(base_block))
    return fail("fft history: the base block size " + std::to_string(base_block) +
                " must be a power of two");
  if (setup.dimension < 1) return fail("history dimension must be at least 1");
  if (threads < 0) return fail("fft history: threads = " + std::to_string(threads) +
                               " must be >= 0 (0 = automatic)");
  for (std::size_t k = 0; k < setup.kernels.size(); ++k) {
    if (setup.kernels[k].lag.size() < setup.capacity + 1) {
      std::ostringstream msg;
      msg << "history kernel " << k << " has " << setup.kernels[k].lag.size()
          << " lag weights, the capacity " << setup.capacity << " needs " << setup.capacity + 1;
      return fail(msg.str());
    }
  }
  return std::make_unique<FftHistoryConvolution>(setup, options);
}

std::size_t EstimateFftHistoryBytes(int dimension, std::size_t capacity, int num_kernels) {
  return EstimateFftHistoryBytes(dimension, capacity, num_kernels, kFftHistoryDefaultBaseBlock);
}

std::size_t EstimateFftHistoryBytes(int dimension, std::size_t capacity, int num_kernels,
                                    std::size_t base_block) {
  if (base_block == 0 || !std::has_single_bit(base_block)) base_block = kFftHistoryDefaultBaseBlock;
  dimension = std::max(dimension, 1);
  num_kernels = std::max(num_kernels, 0);
  const Layout layout = MakeLayout(dimension, capacity, num_kernels, base_block, 0);
  return Arena::HeldBytes(LayoutBytes(layout, dimension, capacity, num_kernels) / sizeof(double),
                          ArenaArrays(layout, num_kernels)) +
         OwnerBytes(layout) + layout.plan_bytes;
}

std::size_t FftHistoryAllocatedBytes(const HistoryConvolution& history) {
  const auto* fft = dynamic_cast<const FftHistoryConvolution*>(&history);
  return fft ? fft->AllocatedBytes() : 0;
}

void StartFftHistoryPlanning(std::size_t capacity) {
  // The lengths of the default base block in order of need. One kernel transforms the
  // fewest block sizes (SquareGoesDirect), so no length is planned that the history, with
  // one kernel or more, does not use.
  const Layout layout = MakeLayout(1, capacity, 1, kFftHistoryDefaultBaseBlock, 1);
  std::vector<std::size_t> lengths;
  for (std::size_t l = 0; l < layout.blocks.size(); ++l)
    if (layout.uses_fft[l]) lengths.push_back(2 * layout.blocks[l]);
  const bool all_cached = std::all_of(lengths.begin(), lengths.end(), [](std::size_t length) {
    return fft::HasCachedRealFftPlan(length, fft::Placement::kInPlace);
  });
  if (all_cached || !HasSecondCore()) return;
  fft::PlanInBackground(lengths, fft::Placement::kInPlace);
}

bool FftHistoryPlansAhead(const HistoryConvolution& history) {
  const auto* fft = dynamic_cast<const FftHistoryConvolution*>(&history);
  return fft && fft->planned_ahead();
}

}  // namespace frode
