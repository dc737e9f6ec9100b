#ifndef FRODE_SOLVERS_HISTORY_FFT_H_
#define FRODE_SOLVERS_HISTORY_FFT_H_

#include <cstddef>
#include <memory>
#include <string>

#include "frode/solvers/history/history_convolution.h"

namespace frode {

// The history sum H_n = sum_{j<n} lag[n-j] g_j on a uniform mesh by the nested block
// splitting of Hairer, Lubich and Schlichte ("Fast numerical solution of nonlinear
// Volterra convolution equations", SIAM J. Sci. Stat. Comput. 6(3), 1985, Sec. 3),
// filled one step at a time as the schemes need it. docs/history.md has the picture.
//
// The lower triangle {(n, j) : j < n} of the Toeplitz matrix is tiled by
//   - near-diagonal pairs in the same base block of r = base_block steps
//     (floor(n/r) = floor(j/r)): summed directly at every Sum, at most r-1 terms;
//   - for every block size L = r, 2r, 4r, ...: squares
//       inputs j in [2kL, (2k+1)L)  x  outputs n in [(2k+1)L, (2k+2)L)
//     (the pairs whose highest differing bit is L).
// A square's input block is complete at the Append that makes size() = (2k+1)L, which
// is exactly the first output it feeds, so its contribution to the next L outputs is
// computed there by one FFT convolution of length 2L (one r2c for g, one c2r per kernel)
// and added to a per-kernel ring of future contributions. Every square of block size L
// uses the lags 1..2L-1 only, so each (block size, kernel) has one weight spectrum,
// computed once. Squares cut short by the capacity (e.g. the single output n = 2^20 of
// capacity 2^20) are summed directly when that is cheaper.
//
// Only the inputs still to be read are kept: every read is a run of the newest inputs (a
// square's block, the near-diagonal part), so g_j lives in column j % G of a ring of G
// columns, G the longest run read (the largest block size, at least r; proof in fft.cc,
// StoredColumns). The top block size L_top (the largest r 2^k <= C) has a single square,
// feeding the P = C + 1 - L_top last outputs; when P <= 2 (capacity r 2^k or r 2^k + 1,
// k >= 1, e.g. N steps with capacity N or N + 1) it is summed directly in two halves, the
// older one added to those outputs as soon as it is complete (step L_top/2), so
// G = L_top/2 instead of L_top. Those P outputs are the one place where the summation
// differs from summing the square in one piece: they may differ from versions before the
// ring (8304fd2) in the last bits (two partial sums; ABM's y_N at 2^16 steps moved by
// 2.3e-15 relative); every other output is bit-identical.
//
// Work: O(N log^2 N) in total (each block size costs O(N d log L)), O(d r) per Sum
// (repeated Sums at the same n cost the same and change nothing), at most one square
// per Append. The transforms' plans (one in-place r2c/c2r pair per length) come from the
// process-wide cache of solvers/fft/real_fft.h, so only the first solve pays for planning,
// and that planning is cut from ~85 ms to ~15 ms of CPU at 2^16 steps by the FFTW wisdom
// the build writes for these lengths (solvers/history/fft_wisdom.h: same plans, same bits)
// and, in a fresh process, made on a second core while the first steps run (FftPlanning).
//
// Memory (bytes; d = dimension, C = capacity, K = kernels, L_max the largest block size
// computed by FFT, G the input ring above (L_top / 2 when the top block size L_top is split,
// else L_top; C + 1 below the first block), F = floor((C+1)/2) + 1, B components
// transformed at a time, min(d, 8) <= B <= 64):
//   8 [ d G                input ring (the inputs still to be read)
//     + K d F              future contributions (a ring: only outputs n..2n are pending)
//     + K (C+1)            lag weights (reversed copy)
//     + K sum_L 2 (L+1)    weight spectra over the FFT block sizes (< 4 K L_max)
//     + 2 T B S ]          FFT work arrays, S = 2 L_max + 2 rounded up to 8, T threads
//   (each array padded to 64 bytes; from 2 MiB on, the whole rounded up to 2 MiB huge pages)
//   + FFTW's plans: fft::PlanBytes(2L) = 20 (2L) + 32768 bytes per FFT block size L.
// EstimateFftHistoryBytes returns exactly this before anything is allocated: for ABM
// (K = 2) about 15 (C+1) doubles at d = 1 (124 MB at C = 2^20; direct: 5) and about
// 1.5 d (C+1) at large d (502 MB at d = 10^4, C = 2^12; direct: d (C+1)).
//
// Accuracy: each FFT square carries an error of a few eps sum_j |lag| |g|; measured
// against long-double sums it is 5-8 eps, below direct summation's own 17-34 eps.
// Non-uniform meshes (or weight-function kernels) are refused with a message pointing to
// `direct` and `soe`.

// Base block size r (a power of two). 32 balances the O(r) direct work per Sum against
// more, smaller transforms (BM_FftBaseBlock in bench/history_bench.cc: 16..64 are within
// a few percent for d = 1; 32 is best at d = 10^4).
inline constexpr std::size_t kFftHistoryDefaultBaseBlock = 32;

// The registry's factory: base block kFftHistoryDefaultBaseBlock.
std::unique_ptr<HistoryConvolution> CreateFftHistoryConvolution(const HistorySetup& setup,
                                                               std::string* error);
// Same, with another base block size r (a power of two >= 1; tests use small r so that
// short histories exercise many block levels).
std::unique_ptr<HistoryConvolution> CreateFftHistoryConvolution(const HistorySetup& setup,
                                                               std::size_t base_block,
                                                               std::string* error);
// Same, with a thread count for the transforms (0 = automatic: one per core, at most 8,
// from d = 1000 components on; 1 below). The components of a square are independent and
// split into contiguous ranges of whole chunks, one per thread, so the sums are
// bit-identical for every thread count; a thread is started per square with at least
// 2^15 values (d x L), smaller squares run on the calling thread. Each thread has its own
// work arrays (the 2 B S term of the memory formula, once per thread). Sum and Append are
// called from one thread, as for every strategy.
std::unique_ptr<HistoryConvolution> CreateFftHistoryConvolution(const HistorySetup& setup,
                                                               std::size_t base_block,
                                                               int threads, std::string* error);

// When the transforms of the block sizes are prepared: their FFTW plans (from the process
// cache, fft::CachedRealFftPlan) and the spectra of the lag weights. Block size L is first
// needed at step L, so the small ones are needed at once and the largest, whose plans cost
// the most (FFTW computes their twiddle factors: ~2/3 of the ~15 ms of planning a fresh
// 2^16-step solve needs), only half-way through. Planning ahead prepares them in that order
// on a thread of its own while the solve thread runs the steps, and the solve thread waits
// for a block size only if it reaches it before it is ready: in a fresh process, on a
// second core, the planning is hidden behind the first half of the solve. The plans and
// spectra are the same either way, so every sum is bit-identical; planning stays
// serialised in real_fft.cc's planner lock, so concurrent solves change nothing either.
// The thread is joined (told to stop after its current length) when the history is
// destroyed; a planning failure (FFTW out of memory) is thrown by the Append that needs
// the block size.
enum class FftPlanning {
  kAutomatic,      // ahead on >= 2 cores when a plan is not cached yet or the spectra are
                   // large (K sum 2L >= 2^15 points: ~1.5 ms of the solve thread at 2^16)
  kInConstructor,  // everything before the constructor returns, on the calling thread
  kAhead,          // always on a planner thread, even with every plan cached (tests)
};

struct FftHistoryOptions {
  std::size_t base_block = kFftHistoryDefaultBaseBlock;  // a power of two >= 1
  int threads = 0;                                       // 0 = automatic (above)
  FftPlanning planning = FftPlanning::kAutomatic;
  // With one kernel its future contributions live in the input ring (fft.cc,
  // SharesTheInputRing: half the memory); false gives them a ring of their own, as with
  // several kernels (tests compare the two bit for bit).
  bool share_input_ring = true;
};

// The factory with every option.
std::unique_ptr<HistoryConvolution> CreateFftHistoryConvolution(const HistorySetup& setup,
                                                               const FftHistoryOptions& options,
                                                               std::string* error);

// For a caller about to compute the weights of an fft history of this capacity (the
// product-integration schemes' GroupedHistory): in a fresh process with a second core,
// starts the planning of its first block size in the background (fft::PlanInBackground),
// so that FFTW's wisdom import and planner set-up (~3 ms, the one part of planning ahead
// the first steps would otherwise wait for) overlap the weights. Returns at once; does
// nothing once that plan is cached or on one core. Changes no result.
void StartFftHistoryPlanning(std::size_t capacity);

// Whether an fft strategy object prepares its transforms on a planner thread (false if
// `history` is not one). Lets tests see which path a solve took.
bool FftHistoryPlansAhead(const HistoryConvolution& history);

// The bytes the strategy will hold (the formula above), for the memory guard.
std::size_t EstimateFftHistoryBytes(int dimension, std::size_t capacity, int num_kernels);
std::size_t EstimateFftHistoryBytes(int dimension, std::size_t capacity, int num_kernels,
                                    std::size_t base_block);

// What an fft strategy object actually allocated (from its containers' sizes, without
// FFTW's plans), or 0 if `history` is not one. Lets tests hold the estimate to account.
std::size_t FftHistoryAllocatedBytes(const HistoryConvolution& history);

}  // namespace frode

#endif  // FRODE_SOLVERS_HISTORY_FFT_H_
