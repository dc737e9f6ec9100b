// The fft history's transforms prepared ahead of need on a planner thread (fft.h,
// FftPlanning): the same plans and spectra as preparing them in the constructor, so every
// sum and every solve is bit-identical to that and to the bits recorded before the planner
// thread existed; the automatic choice plans ahead exactly when a plan is missing; a
// history destroyed before its planning is done, and many planning at once, are safe.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "frode/solvers/fft/real_fft.h"
#include "frode/solvers/history/fft.h"
#include "frode/solvers/history/history_convolution.h"
#include "frode/solvers/mesh.h"
#include "frode/solvers/solve.h"
#include "frode/verification/problem_catalog.h"

namespace frode {
namespace {

// FNV-1a over the bytes of doubles: any changed bit changes it.
class Fingerprint {
 public:
  void Add(double value) {
    unsigned char bytes[sizeof(double)];
    std::memcpy(bytes, &value, sizeof(double));
    for (unsigned char b : bytes) hash_ = (hash_ ^ b) * 1099511628211ull;
  }
  std::uint64_t value() const { return hash_; }

 private:
  std::uint64_t hash_ = 14695981039346656037ull;
};

// Recorded at main cf85deb, before planning ahead (every level prepared in the
// constructor, each spectrum transformed in a work array and copied).
constexpr std::uint64_t kRandomHistoryFingerprint = 0xbf52d16fc9b86588ull;
// Re-recorded when the input ring split the top square (capacity 2^16 + 1, fft.cc's
// SplitsTopSquare): y_65536, the one value its split sum feeds, moved from
// 0.42758357771381916 to 0.42758357771382016 (direct: ...905, both within 3e-15); every
// other value kept the bits of cf85deb (0xfddf3abc6ec7e68f).
constexpr std::uint64_t kRelaxation65536Fingerprint = 0xd913794616e954a1ull;
// The sums n < 1024 of capacity 1025 (d = 3, r = 4) and n < 2048 of capacity 2048 (d = 1,
// r = 32), recorded with 8304fd2's fft.cc, before the input ring.
constexpr std::uint64_t kSplit1025Fingerprint = 0x757ac3ce28ff19d9ull;
constexpr std::uint64_t kSplit2048Fingerprint = 0x700a0f64bac213dfull;

// Two kernels of weights uniform in [-1, 1], drawn from `rng`.
HistorySetup RandomSetup(int dimension, std::size_t capacity, const Mesh* mesh,
                         std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  HistorySetup setup;
  setup.dimension = dimension;
  setup.capacity = capacity;
  setup.mesh = mesh;
  setup.kernels.resize(2);
  for (HistoryKernel& k : setup.kernels) {
    k.lag.resize(capacity + 1);
    for (double& w : k.lag) w = u(rng);
  }
  return setup;
}

HistorySetup RandomSetup(int dimension, std::size_t capacity, const Mesh* mesh,
                         unsigned seed) {
  std::mt19937 rng(seed);
  return RandomSetup(dimension, capacity, mesh, rng);
}

std::unique_ptr<HistoryConvolution> Create(const HistorySetup& setup, std::size_t base_block,
                                           FftPlanning planning) {
  FftHistoryOptions options;
  options.base_block = base_block;
  options.threads = 1;
  options.planning = planning;
  std::string error;
  auto history = CreateFftHistoryConvolution(setup, options, &error);
  EXPECT_NE(history, nullptr) << error;
  return history;
}

// Every sum of both kernels at every step n < hashed (all by default), fed values uniform
// in [-1, 1] from `rng`, as a fingerprint.
std::uint64_t RunHistory(HistoryConvolution& history, std::size_t capacity, std::mt19937 rng,
                         std::size_t hashed = SIZE_MAX) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int d = history.dimension();
  Eigen::VectorXd g(d), sum(d);
  Fingerprint f;
  for (std::size_t n = 0; n <= capacity; ++n) {
    for (int k = 0; k < 2; ++k) {
      history.Sum(k, sum);
      if (n < hashed)
        for (int i = 0; i < d; ++i) f.Add(sum[i]);
    }
    for (int i = 0; i < d; ++i) g[i] = u(rng);
    history.Append(g);
  }
  return f.value();
}

TEST(FftPlanAhead, SumsAreTheBitsRecordedBeforeThePlannerThreadExisted) {
  const std::size_t capacity = 1000;
  const Mesh mesh = Mesh::Uniform(0.0, 1.0, capacity);
  // The recorded run drew the weights and then the values from one generator.
  std::mt19937 rng(7);
  const HistorySetup setup = RandomSetup(3, capacity, &mesh, rng);
  for (FftPlanning planning : {FftPlanning::kAhead, FftPlanning::kInConstructor}) {
    auto history = Create(setup, 4, planning);
    ASSERT_NE(history, nullptr);
    EXPECT_EQ(FftHistoryPlansAhead(*history), planning == FftPlanning::kAhead);
    // The values continue the generator after the weights.
    EXPECT_EQ(RunHistory(*history, capacity, rng), kRandomHistoryFingerprint)
        << "planning " << static_cast<int>(planning);
  }
}

// The input ring sums the top square of capacities r 2^k and r 2^k + 1 in two halves
// (fft.h): every output before the top block size L_top keeps the bits it had before the
// ring (recorded with 8304fd2's fft.cc), and the split outputs agree with direct to
// rounding (fft_history_test.cc, FftHistoryInputRing.*).
TEST(FftPlanAhead, TheSplitTopSquareLeavesEveryOtherSumAsRecordedBeforeTheRing) {
  using Size = std::size_t;
  for (const auto& [d, capacity, base_block, top, recorded] :
       {std::tuple{3, Size{1025}, Size{4}, Size{1024}, kSplit1025Fingerprint},
        std::tuple{1, Size{2048}, Size{32}, Size{2048}, kSplit2048Fingerprint}}) {
    const Mesh mesh = Mesh::Uniform(0.0, 1.0, capacity);
    const HistorySetup setup = RandomSetup(d, capacity, &mesh, 17);
    auto history = Create(setup, base_block, FftPlanning::kInConstructor);
    ASSERT_NE(history, nullptr);
    const std::uint64_t sums = RunHistory(*history, capacity, std::mt19937(18), top);
    EXPECT_EQ(sums, recorded) << "capacity " << capacity << ": 0x" << std::hex << sums;
  }
}

TEST(FftPlanAhead, SumsAreBitIdenticalToPreparingInTheConstructor) {
  // (dimension, capacity, base block): scalar and vector, capacities that are and are not
  // powers of two, base blocks that give 2..12 FFT levels.
  for (const auto& [d, capacity, base_block] :
       {std::tuple{1, std::size_t{4096}, std::size_t{32}},
        std::tuple{1, std::size_t{3001}, std::size_t{1}},
        std::tuple{5, std::size_t{1500}, std::size_t{8}},
        std::tuple{2, std::size_t{65}, std::size_t{4}}}) {
    const Mesh mesh = Mesh::Uniform(0.0, 1.0, capacity);
    const HistorySetup setup = RandomSetup(d, capacity, &mesh, 11);
    auto ahead = Create(setup, base_block, FftPlanning::kAhead);
    auto now = Create(setup, base_block, FftPlanning::kInConstructor);
    ASSERT_TRUE(ahead && now);
    EXPECT_TRUE(FftHistoryPlansAhead(*ahead));
    EXPECT_FALSE(FftHistoryPlansAhead(*now));
    EXPECT_EQ(RunHistory(*ahead, capacity, std::mt19937(12)),
              RunHistory(*now, capacity, std::mt19937(12)))
        << "d " << d << " capacity " << capacity << " base block " << base_block;
    EXPECT_EQ(FftHistoryAllocatedBytes(*ahead), FftHistoryAllocatedBytes(*now));
  }
}

// The CLI's case (ABM + fft, 2^16 steps, D^0.5 y = -y): in a fresh process (ctest runs every
// test in its own) its plans are not cached, so the history plans ahead.
TEST(FftPlanAhead, TheColdSolveOfTheCliCaseGivesTheRecordedBits) {
  const CatalogProblem problem = MakeRelaxation(0.5, -1.0, 1.0, 0.0, 1.0);
  SolverOptions options;
  options.scheme = SchemeType::kAbm;
  options.history = HistoryType::kFft;
  options.num_steps = 65536;
  for (int run = 0; run < 2; ++run) {  // cold (in a fresh process), then warm
    const Solution solution = Solve(problem.problem, options);
    ASSERT_TRUE(solution.IsUsable()) << solution.message;
    Fingerprint f;
    for (Eigen::Index j = 0; j < solution.y.cols(); ++j)
      for (Eigen::Index i = 0; i < solution.y.rows(); ++i) f.Add(solution.y(i, j));
    EXPECT_EQ(f.value(), kRelaxation65536Fingerprint) << "run " << run;
  }
}

// kAutomatic plans ahead (on a second core) when one of the history's plans is not cached,
// or when its spectra are large enough to be worth a thread (K sum 2L >= 2^15 points);
// once a small history has used all its levels, the next one prepares in its constructor.
TEST(FftPlanAhead, AutomaticPlansAheadWhenAPlanIsMissingOrTheSpectraAreLarge) {
  const bool cores = std::thread::hardware_concurrency() >= 2;
  // capacity 3000: FFT block sizes 32 .. 2048, lengths 64 .. 4096, 2 (64 + ... + 4096) =
  // 16256 points; capacity 20000: lengths 64 .. 16384, 65408 points.
  for (const auto& [capacity, top, large] :
       {std::tuple{std::size_t{3000}, std::size_t{4096}, false},
        std::tuple{std::size_t{20000}, std::size_t{16384}, true}}) {
    const Mesh mesh = Mesh::Uniform(0.0, 1.0, capacity);
    const HistorySetup setup = RandomSetup(1, capacity, &mesh, 3);
    bool missing = false;
    for (std::size_t length = 64; length <= top; length *= 2)
      missing = missing || !fft::HasCachedRealFftPlan(length, fft::Placement::kInPlace);
    auto first = Create(setup, 32, FftPlanning::kAutomatic);
    ASSERT_NE(first, nullptr);
    EXPECT_EQ(FftHistoryPlansAhead(*first), (missing || large) && cores) << capacity;
    const std::uint64_t sums = RunHistory(*first, capacity, std::mt19937(4));  // uses every level
    for (std::size_t length = 64; length <= top; length *= 2)
      EXPECT_TRUE(fft::HasCachedRealFftPlan(length, fft::Placement::kInPlace)) << length;
    auto second = Create(setup, 32, FftPlanning::kAutomatic);
    ASSERT_NE(second, nullptr);
    EXPECT_EQ(FftHistoryPlansAhead(*second), large && cores) << capacity;
    EXPECT_EQ(RunHistory(*second, capacity, std::mt19937(4)), sums) << capacity;
  }
}

// The background start of a fresh process (GroupedHistory calls it before the weights):
// it plans the history's lengths into the cache, in order, each once (a length another
// thread is planning is waited for, not planned again), and the history that follows,
// planning ahead or not, gives the sums of preparing everything in its constructor.
TEST(FftPlanAhead, StartingThePlanningBeforeTheWeightsChangesNoSum) {
  const std::size_t capacity = 30000;  // lengths 64 .. 32768
  const Mesh mesh = Mesh::Uniform(0.0, 1.0, capacity);
  const HistorySetup setup = RandomSetup(1, capacity, &mesh, 13);
  StartFftHistoryPlanning(capacity);
  auto history = Create(setup, 32, FftPlanning::kAutomatic);
  ASSERT_NE(history, nullptr);
  const std::uint64_t sums = RunHistory(*history, capacity, std::mt19937(14));
  for (std::size_t length = 64; length <= 32768; length *= 2)
    EXPECT_TRUE(fft::HasCachedRealFftPlan(length, fft::Placement::kInPlace)) << length;
  auto reference = Create(setup, 32, FftPlanning::kInConstructor);
  ASSERT_NE(reference, nullptr);
  EXPECT_EQ(RunHistory(*reference, capacity, std::mt19937(14)), sums);
  StartFftHistoryPlanning(capacity);  // everything cached: nothing to do
  StartFftHistoryPlanning(0);         // no transforms at all
}

// Destroyed at once, or after a few steps, while the planner thread is still at work: it
// stops after its current length and is joined before the arrays go (ASan, TSan).
TEST(FftPlanAhead, AHistoryDestroyedBeforeItsPlanningIsDoneIsSafe) {
  const std::size_t capacity = 1 << 15;
  const Mesh mesh = Mesh::Uniform(0.0, 1.0, capacity);
  const HistorySetup setup = RandomSetup(1, capacity, &mesh, 5);
  for (std::size_t steps : {std::size_t{0}, std::size_t{1}, std::size_t{100}}) {
    auto history = Create(setup, 32, FftPlanning::kAhead);
    ASSERT_NE(history, nullptr);
    Eigen::VectorXd g(1);
    for (std::size_t n = 0; n < steps; ++n) {
      g[0] = 1.0 / (1.0 + static_cast<double>(n));
      history->Append(g);
    }
    EXPECT_EQ(history->size(), steps);
  }
}

// Users solving many problems at once: histories planning ahead on several threads (each
// with its own planner thread, all planning serialised in real_fft.cc) give the serial sums.
TEST(ThreadSafety, FftHistoriesPlanningAheadOnThreadsGiveTheSerialResult) {
  const std::size_t capacity = 3000;
  const Mesh mesh = Mesh::Uniform(0.0, 1.0, capacity);
  const HistorySetup setup = RandomSetup(2, capacity, &mesh, 8);
  auto serial = Create(setup, 16, FftPlanning::kInConstructor);
  ASSERT_NE(serial, nullptr);
  const std::uint64_t expected = RunHistory(*serial, capacity, std::mt19937(9));
  constexpr int kThreads = 4;
  std::vector<std::uint64_t> results(kThreads, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      auto history = Create(setup, 16, FftPlanning::kAhead);
      if (history) results[t] = RunHistory(*history, capacity, std::mt19937(9));
    });
  }
  for (std::thread& thread : threads) thread.join();
  for (int t = 0; t < kThreads; ++t) EXPECT_EQ(results[t], expected) << "thread " << t;
}

}  // namespace
}  // namespace frode
