// The fft history strategy against direct summation: every n, several dimensions and
// kernels, capacities that are and are not powers of two, base blocks small enough that
// short histories run through every block level, and full ABM solves.
#include "frode/solvers/history/fft.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <string>
#include <tuple>
#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "frode/solvers/history/history_convolution.h"
#include "frode/solvers/mesh.h"
#include "frode/solvers/schemes/product_integration_weights.h"
#include "frode/solvers/solve.h"
#include "frode/verification/problem_catalog.h"

#if defined(__SANITIZE_ADDRESS__)
#define FRODE_TEST_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define FRODE_TEST_UNDER_ASAN 1
#endif
#endif
#ifdef FRODE_TEST_UNDER_ASAN
#include <sanitizer/allocator_interface.h>
#endif

namespace frode {
namespace {

constexpr double kTolerance = 1e-12;

struct Histories {
  std::unique_ptr<HistoryConvolution> fft, direct, scale;  // scale: sum |w| |g| by direct
};

// The same setup for fft and direct, plus a direct object over |lag| that, fed |g|,
// gives the scale sum_j |w_{n-j}| |g_j| the relative error is measured against.
Histories MakeHistories(const HistorySetup& setup, std::size_t base_block) {
  Histories h;
  std::string error;
  h.fft = CreateFftHistoryConvolution(setup, base_block, &error);
  EXPECT_NE(h.fft, nullptr) << error;
  h.direct = CreateHistoryConvolution(HistoryType::kDirect, setup, &error);
  HistorySetup abs_setup = setup;
  for (HistoryKernel& k : abs_setup.kernels)
    for (double& w : k.lag) w = std::abs(w);
  h.scale = CreateHistoryConvolution(HistoryType::kDirect, abs_setup, &error);
  return h;
}

// Feeds g_0..g_{capacity} (one more than is ever summed, as the schemes do) and compares
// every H_n, n = 0..capacity, of every kernel. Returns the largest relative error.
double CompareAtEveryStep(const HistorySetup& setup, std::size_t base_block,
                          const std::function<double()>& next_value,
                          double tolerance = kTolerance) {
  Histories h = MakeHistories(setup, base_block);
  if (!h.fft) return INFINITY;
  const int d = setup.dimension;
  Eigen::VectorXd g(d), fft_sum(d), direct_sum(d), scale(d);
  double worst = 0.0;
  for (std::size_t n = 0; n <= setup.capacity; ++n) {
    EXPECT_EQ(h.fft->size(), n);
    for (int k = 0; k < static_cast<int>(setup.kernels.size()); ++k) {
      h.fft->Sum(k, fft_sum);
      h.direct->Sum(k, direct_sum);
      h.scale->Sum(k, scale);
      for (int i = 0; i < d; ++i) {
        const double error = std::abs(fft_sum[i] - direct_sum[i]);
        const double relative = scale[i] > 0.0 ? error / scale[i] : error;
        worst = std::max(worst, relative);
        if (relative > tolerance) {
          ADD_FAILURE() << "n " << n << " kernel " << k << " component " << i << ": fft "
                        << fft_sum[i] << " direct " << direct_sum[i] << " scale " << scale[i];
          return worst;
        }
      }
    }
    for (int i = 0; i < d; ++i) g[i] = next_value();
    // Direct stores exactly `capacity` values; the extra one goes to fft only.
    if (n < setup.capacity) {
      h.direct->Append(g);
      h.scale->Append(g.cwiseAbs());
    }
    h.fft->Append(g);
  }
  return worst;
}

HistorySetup RandomSetup(int dimension, std::size_t capacity, int num_kernels,
                         const Mesh* mesh, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  HistorySetup setup;
  setup.dimension = dimension;
  setup.capacity = capacity;
  setup.mesh = mesh;
  setup.kernels.resize(num_kernels);
  for (HistoryKernel& k : setup.kernels) {
    k.lag.resize(capacity + 1);
    for (double& w : k.lag) w = u(rng);
  }
  return setup;
}

// An fft history over `kernels` kernels of random weights (the mesh is read only by the
// factory).
std::unique_ptr<HistoryConvolution> MakeRandomFft(int dimension, std::size_t capacity,
                                                  int kernels, std::size_t base_block,
                                                  int threads, unsigned seed) {
  const Mesh mesh = Mesh::Uniform(0.0, 1.0, std::max<std::size_t>(capacity, 1));
  std::mt19937 rng(seed);
  std::string error;
  auto history = CreateFftHistoryConvolution(
      RandomSetup(dimension, capacity, kernels, &mesh, rng), base_block, threads, &error);
  EXPECT_NE(history, nullptr) << error;
  return history;
}

// (dimension, capacity, base block)
using Case = std::tuple<int, std::size_t, std::size_t>;
class FftHistoryAgreesWithDirect : public ::testing::TestWithParam<Case> {};

// CompareAtEveryStep with two kernels of random weights and random values, all uniform in
// [-1, 1] from one generator seeded with `seed`.
double CompareRandomAtEveryStep(const Case& c, unsigned seed, double tolerance, int kernels = 2) {
  const auto [dimension, capacity, base_block] = c;
  const Mesh mesh = Mesh::Uniform(0.0, 1.0, std::max<std::size_t>(capacity, 1));
  std::mt19937 rng(seed);
  const HistorySetup setup = RandomSetup(dimension, capacity, kernels, &mesh, rng);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return CompareAtEveryStep(setup, base_block, [&] { return u(rng); }, tolerance);
}

TEST_P(FftHistoryAgreesWithDirect, AtEveryStepWithRandomWeightsAndTwoKernels) {
  const auto [dimension, capacity, base_block] = GetParam();
  const double worst = CompareRandomAtEveryStep(
      GetParam(), static_cast<unsigned>(1000 * dimension + capacity + base_block), kTolerance);
  EXPECT_LE(worst, kTolerance);
  RecordProperty("worst_relative_error", std::to_string(worst));
}

INSTANTIATE_TEST_SUITE_P(
    Capacities, FftHistoryAgreesWithDirect,
    ::testing::Values(Case{1, 0, 64}, Case{1, 1, 64}, Case{1, 1, 1}, Case{1, 2, 1},
                      Case{1, 1000, 64}, Case{1, 1024, 64}, Case{1, 4097, 64},
                      Case{1, 4097, 1}, Case{1, 1023, 16}, Case{3, 1000, 4},
                      Case{3, 1024, 64}, Case{3, 4097, 16}, Case{9, 600, 1},
                      Case{50, 1000, 64}, Case{50, 1024, 8}, Case{50, 333, 1},
                      Case{70, 700, 16}),  // 70 = one chunk of 64 + 6
    [](const ::testing::TestParamInfo<Case>& info) {
      return "d" + std::to_string(std::get<0>(info.param)) + "_N" +
             std::to_string(std::get<1>(info.param)) + "_r" +
             std::to_string(std::get<2>(info.param));
    });

TEST(FftHistory, AgreesWithDirectOnFractionalWeightsOverALongHistory) {
  // The ABM weights themselves, singular (alpha = 0.3) and growing (alpha = 1.7), over
  // 2^14 + 3 steps with the default base block: every block level up to 8192.
  const std::size_t capacity = (1 << 14) + 3;
  const Mesh mesh = Mesh::Uniform(0.0, 1.0, capacity);
  const double h = mesh.uniform_step();
  HistorySetup setup;
  setup.capacity = capacity;
  setup.mesh = &mesh;
  setup.kernels.push_back({RectangleLagWeights(0.3, h, capacity), {}, {}});
  setup.kernels.push_back({TrapezoidLagWeights(1.7, h, capacity), {}, {}});
  std::mt19937 rng(3);
  std::normal_distribution<double> normal(1.0, 1.0);
  const double worst =
      CompareAtEveryStep(setup, kFftHistoryDefaultBaseBlock, [&] { return normal(rng); });
  EXPECT_LE(worst, kTolerance);
}

TEST(FftHistory, RepeatedSumsAtTheSameStepAreIdenticalAndChangeNothing) {
  const std::size_t capacity = 300;
  auto fft = MakeRandomFft(3, capacity, 2, 4, 0, 11);
  ASSERT_NE(fft, nullptr);
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd first(3), again(3), other(3);
  for (std::size_t n = 0; n < capacity; ++n) {
    fft->Sum(0, first);
    fft->Sum(1, other);
    fft->Sum(0, again);
    EXPECT_EQ(first, again) << "n " << n;
    fft->Sum(1, again);
    EXPECT_EQ(other, again) << "n " << n;
    EXPECT_EQ(fft->size(), n);
    fft->Append(Eigen::Vector3d(u(rng), u(rng), u(rng)));
  }
}

TEST(FftHistory, IsRegisteredAndCreatedThroughTheRegistry) {
  EXPECT_TRUE(IsAvailable(HistoryType::kFft));
  EXPECT_EQ(std::string(ToString(HistoryType::kFft)), "fft");
  const Mesh mesh = Mesh::Uniform(0.0, 1.0, 10);
  std::mt19937 rng(1);
  std::string error;
  auto history =
      CreateHistoryConvolution(HistoryType::kFft, RandomSetup(2, 10, 1, &mesh, rng), &error);
  ASSERT_NE(history, nullptr) << error;
  EXPECT_EQ(history->dimension(), 2);
  EXPECT_GT(FftHistoryAllocatedBytes(*history), 0u);
}

TEST(FftHistory, RefusesANonUniformMeshAndPointsToDirectOrSoe) {
  const Mesh graded = Mesh::Graded(0.0, 1.0, 20, 2.0);
  // Weight-function kernels (what a scheme builds on a graded mesh) ...
  HistorySetup setup;
  setup.capacity = 20;
  setup.mesh = &graded;
  setup.kernels.push_back(
      {{}, [&](std::size_t n, std::size_t j) { return graded.t(n) - graded.t(j); }, {}});
  std::string error;
  EXPECT_EQ(CreateHistoryConvolution(HistoryType::kFft, setup, &error), nullptr);
  EXPECT_NE(error.find("uniform mesh"), std::string::npos) << error;
  EXPECT_NE(error.find("--history direct"), std::string::npos) << error;
  EXPECT_NE(error.find("--history soe"), std::string::npos) << error;
  // ... and lag weights that claim to belong to a graded mesh.
  setup.kernels[0] = {std::vector<double>(21, 1.0), {}, {}};
  error.clear();
  EXPECT_EQ(CreateHistoryConvolution(HistoryType::kFft, setup, &error), nullptr);
  EXPECT_NE(error.find("uniform mesh"), std::string::npos) << error;
}

TEST(FftHistory, RejectsTooFewLagWeightsAndABadBaseBlock) {
  const Mesh mesh = Mesh::Uniform(0.0, 1.0, 10);
  HistorySetup setup;
  setup.capacity = 10;
  setup.mesh = &mesh;
  setup.kernels.push_back({std::vector<double>(5, 1.0), {}, {}});
  std::string error;
  EXPECT_EQ(CreateHistoryConvolution(HistoryType::kFft, setup, &error), nullptr);
  EXPECT_NE(error.find("lag weights"), std::string::npos) << error;
  setup.kernels[0].lag.assign(11, 1.0);
  EXPECT_EQ(CreateFftHistoryConvolution(setup, 48, &error), nullptr);
  EXPECT_NE(error.find("power of two"), std::string::npos) << error;
}

// One thread against three, every sum of both kernels at every step.
void ExpectThreadedBitIdentical(int d, std::size_t capacity) {
  const Mesh mesh = Mesh::Uniform(0.0, 1.0, capacity);
  std::mt19937 rng(21);
  const HistorySetup setup = RandomSetup(d, capacity, 2, &mesh, rng);
  std::string error;
  auto one = CreateFftHistoryConvolution(setup, 32, 1, &error);
  ASSERT_NE(one, nullptr) << error;
  auto three = CreateFftHistoryConvolution(setup, 32, 3, &error);
  ASSERT_NE(three, nullptr) << error;
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd g(d), a(d), b(d);
  for (std::size_t n = 0; n <= capacity; ++n) {
    for (int k = 0; k < 2; ++k) {
      one->Sum(k, a);
      three->Sum(k, b);
      ASSERT_TRUE((a.array() == b.array()).all())
          << "capacity " << capacity << " n " << n << " kernel " << k;
    }
    for (int i = 0; i < d; ++i) g[i] = u(rng);
    one->Append(g);
    three->Append(g);
  }
  EXPECT_EQ(CreateFftHistoryConvolution(setup, 32, -1, &error), nullptr);
  EXPECT_THAT(error, ::testing::HasSubstr("threads = -1"));
}

// Threads for large d: the components of a square are split between threads, each
// computed by the same operations as with one thread, so every sum is bit-identical. d =
// 1500 with base block 32 makes every square from L = 32 on threaded (d L >= 2^15), and
// the chunk ranges end mid-way (1500 is not a multiple of the 64-component chunk).
TEST(FftHistory, ThreadedSquaresAreBitIdenticalToOneThread) {
  const int d = 1500;
  // Squares of L = 32, 64 and 128; with 257 also the split top square of 256.
  for (const std::size_t capacity : {std::size_t{160}, std::size_t{257}})
    ExpectThreadedBitIdentical(d, capacity);
}

// ---- the input ring: only the inputs still to be read are kept ----

// Capacities 2^k (the top square split in halves, its one output summed in two parts),
// 2^k + 1 (split, two outputs), 2^k - 1 and 3 2^k (not split; the ring is the largest
// block), base blocks down to 1, scalar and vector, two kernels: every output agrees with
// direct to rounding. 1e-14 relative to sum |w||g| is ~45 eps: direct's own error is up to
// ~34 eps, fft's ~8 (docs/history.md, "Accuracy").
TEST(FftHistoryInputRing, EveryOutputAgreesWithDirectToRounding) {
  for (const auto& [d, capacity, base_block] :
       {Case{1, 1024, 4}, Case{1, 1025, 1}, Case{1, 1023, 2}, Case{1, 768, 4},
        Case{1, 2048, 32}, Case{1, 2049, 32}, Case{3, 512, 1}, Case{3, 513, 8},
        Case{3, 511, 4}, Case{3, 384, 2}, Case{9, 256, 16}, Case{70, 257, 4},
        Case{2, 64, 32}, Case{2, 65, 32}, Case{2, 31, 32}}) {
    const double worst = CompareRandomAtEveryStep(
        {d, capacity, base_block}, static_cast<unsigned>(7 * d + capacity + base_block), 1e-14);
    EXPECT_LE(worst, 1e-14) << "d " << d << " capacity " << capacity << " r " << base_block;
  }
}

// d = 3, capacity 2^10, base block 32, two kernels: the input ring has 512 columns (the
// largest block read once the top square of 1024 is split), not capacity + 1 = 1025.
// Everything else as fft.h's formula: the future ring floor(1025/2) + 1 = 513 columns per
// kernel, 1025 reversed lags per kernel, spectra 2 (L + 1) for the FFT block sizes
// L = 32 .. 512 per kernel (the top one goes direct), and one pair of work arrays of
// B = 3 components x S = 2 512 + 2 rounded up to 1032 doubles.
TEST(FftHistoryInputRing, AllocatesTheLongestReadInsteadOfEveryInput) {
  const std::size_t capacity = 1024;
  auto history = MakeRandomFft(3, capacity, 2, 32, 1, 2);
  ASSERT_NE(history, nullptr);
  const std::size_t spectra = 2 * ((32 + 1) + (64 + 1) + (128 + 1) + (256 + 1) + (512 + 1));
  const std::size_t doubles = 3 * 512 + 2 * 3 * 513 + 2 * 1025 + 2 * spectra + 2 * 3 * 1032;
  EXPECT_EQ(FftHistoryAllocatedBytes(*history), 8 * doubles);
  EXPECT_GE(EstimateFftHistoryBytes(3, capacity, 2), 8 * doubles);
  // Capacity 2^10 + 2 feeds three outputs from the top square, too many for the future
  // ring to hold at step 512 (fft.cc, SplitsTopSquare): it keeps 1024 inputs.
  auto unsplit = MakeRandomFft(3, capacity + 2, 2, 32, 1, 3);
  ASSERT_NE(unsplit, nullptr);
  const std::size_t wider_doubles =
      3 * 1024 + 2 * 3 * 514 + 2 * 1027 + 2 * spectra + 2 * 3 * 1032;
  EXPECT_EQ(FftHistoryAllocatedBytes(*unsplit), 8 * wider_doubles);
}

// The ring has no room for a value beyond the capacity and lag[n] ends at n = capacity:
// both are caller bugs and throw, as before the ring, instead of overwriting a live input.
TEST(FftHistoryInputRing, AnAppendOrSumBeyondTheCapacityThrows) {
  for (std::size_t capacity : {std::size_t{0}, std::size_t{40}, std::size_t{64}}) {
    auto history = MakeRandomFft(2, capacity, 1, 8, 0, 4);
    ASSERT_NE(history, nullptr);
    Eigen::VectorXd g = Eigen::VectorXd::Ones(2), out(2);
    for (std::size_t n = 0; n < capacity; ++n) history->Append(g);
    history->Sum(0, out);  // n = capacity: the last output
    history->Append(g);    // g_capacity, appended after the last Sum as the schemes do
    EXPECT_THROW(history->Sum(0, out), std::logic_error) << capacity;
    EXPECT_THROW(history->Append(g), std::logic_error) << capacity;
    EXPECT_EQ(history->size(), capacity + 1);
  }
}

// ---- one kernel: the future contributions in the input ring (fft.cc, SharesTheInputRing) ----

// The cases of the input ring and of the parametrised comparison, with one kernel: split
// and unsplit top squares, base blocks down to 1, transformed and direct squares whose
// outputs overwrite their own inputs (capacity 2^k + 2: the top square of three outputs
// goes direct, its outputs in the columns of g_0..g_2). The d = 1 cases keep a future
// ring of their own (SharesTheInputRing), so that layout is covered with one kernel too.
TEST(FftHistorySharedRing, OneKernelAgreesWithDirectAtEveryStep) {
  for (const auto& c :
       {Case{1, 1024, 4}, Case{1, 1025, 1}, Case{1, 1023, 2}, Case{1, 768, 4},
        Case{1, 2048, 32}, Case{1, 2049, 32}, Case{1, 1026, 32}, Case{3, 512, 1},
        Case{3, 513, 8}, Case{3, 514, 8}, Case{3, 511, 4}, Case{3, 384, 2},
        Case{9, 256, 16}, Case{70, 257, 4}, Case{70, 700, 16}, Case{2, 64, 32},
        Case{2, 65, 32}, Case{2, 66, 32}, Case{2, 31, 32}, Case{1, 0, 64}, Case{1, 1, 1},
        Case{1, 2, 1}, Case{1, 4097, 64}, Case{3, 4097, 16}}) {
    const auto [d, capacity, base_block] = c;
    const double worst = CompareRandomAtEveryStep(
        c, static_cast<unsigned>(11 * d + capacity + base_block), 1e-14, 1);
    EXPECT_LE(worst, 1e-14) << "d " << d << " capacity " << capacity << " r " << base_block;
  }
}

// Sharing changes where the contributions live, not how they are summed: every sum is
// bit-identical to the history with a future ring of its own (up to the sign of an exact
// zero), with one thread and with squares split between threads (d = 1500). A scalar
// history does not share (the owner indices would take what the future ring takes).
TEST(FftHistorySharedRing, SumsAreBitIdenticalToAFutureRingOfTheirOwn) {
  for (const auto& [d, capacity, base_block] :
       {Case{2, 4097, 32}, Case{2, 4099, 8}, Case{3, 1025, 4}, Case{3, 1026, 4},
        Case{70, 700, 16}, Case{1500, 257, 32}, Case{1500, 160, 32}}) {
    const Mesh mesh = Mesh::Uniform(0.0, 1.0, capacity);
    std::mt19937 rng(static_cast<unsigned>(d + capacity));
    const HistorySetup setup = RandomSetup(d, capacity, 1, &mesh, rng);
    FftHistoryOptions options;
    options.base_block = base_block;
    std::string error;
    auto shared = CreateFftHistoryConvolution(setup, options, &error);
    options.share_input_ring = false;
    auto own = CreateFftHistoryConvolution(setup, options, &error);
    ASSERT_NE(shared, nullptr) << error;
    ASSERT_NE(own, nullptr) << error;
    EXPECT_LT(FftHistoryAllocatedBytes(*shared), FftHistoryAllocatedBytes(*own));
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Eigen::VectorXd g(d), a(d), b(d);
    for (std::size_t n = 0; n <= capacity; ++n) {
      shared->Sum(0, a);
      own->Sum(0, b);
      ASSERT_TRUE((a.array() == b.array()).all())
          << "d " << d << " capacity " << capacity << " n " << n;
      for (int i = 0; i < d; ++i) g[i] = u(rng);
      shared->Append(g);
      own->Append(g);
    }
  }
}

// d = 3, capacity 2^10, base block 32, one kernel: the input ring's 512 columns also hold
// the future contributions, the split top square's one output has a column aside, and
// each ring column has its owner's index; no future ring of 513 columns.
TEST(FftHistorySharedRing, AllocatesOneRingForInputsAndContributions) {
  const std::size_t capacity = 1024;
  auto history = MakeRandomFft(3, capacity, 1, 32, 1, 2);
  ASSERT_NE(history, nullptr);
  const std::size_t spectra = 2 * ((32 + 1) + (64 + 1) + (128 + 1) + (256 + 1) + (512 + 1));
  const std::size_t doubles = 3 * 512 + 3 * 1 + 1025 + spectra + 2 * 3 * 1032;
  EXPECT_EQ(FftHistoryAllocatedBytes(*history), 8 * doubles + 8 * 512);
  EXPECT_GE(EstimateFftHistoryBytes(3, capacity, 1), 8 * doubles + 8 * 512);
}

// ---- memory estimate ----

TEST(FftHistoryEstimate, IsMonotoneInCapacityDimensionAndKernels) {
  std::size_t previous = 0;
  for (std::size_t capacity = 0; capacity <= 5000; capacity += 7) {
    const std::size_t bytes = EstimateFftHistoryBytes(1, capacity, 2);
    EXPECT_GE(bytes, previous) << "capacity " << capacity;
    previous = bytes;
  }
  // From 2 MiB on the arena is whole 2 MiB huge pages (fft.h), so a small step may round
  // to the same estimate; below, every step grows it, and a larger step always does.
  const auto expect_grows = [](std::size_t smaller, std::size_t larger) {
    EXPECT_LE(smaller, larger);
    if (larger < (std::size_t{2} << 20)) {
      EXPECT_LT(smaller, larger);
    }
  };
  for (int p = 10; p <= 24; ++p) {  // across a power of two a block size appears
    const std::size_t c = std::size_t{1} << p;
    expect_grows(EstimateFftHistoryBytes(1, c - 1, 2), EstimateFftHistoryBytes(1, c, 2));
    expect_grows(EstimateFftHistoryBytes(1, c, 2), EstimateFftHistoryBytes(1, c + 1, 2));
    EXPECT_LT(EstimateFftHistoryBytes(1, c, 2), EstimateFftHistoryBytes(1, 2 * c, 2));
  }
  for (int d = 1; d < 40; ++d)
    expect_grows(EstimateFftHistoryBytes(d, 4096, 2), EstimateFftHistoryBytes(d + 1, 4096, 2));
  EXPECT_LT(EstimateFftHistoryBytes(20, 4096, 2), EstimateFftHistoryBytes(40, 4096, 2));
  for (int k = 0; k < 4; ++k)
    expect_grows(EstimateFftHistoryBytes(3, 4096, k), EstimateFftHistoryBytes(3, 4096, k + 1));
  // Large sizes must not overflow or wrap around.
  EXPECT_GT(EstimateFftHistoryBytes(10000, std::size_t{1} << 20, 2),
            EstimateFftHistoryBytes(10000, std::size_t{1} << 12, 2));
}

TEST(FftHistoryEstimate, CoversWhatTheObjectAllocatesAndIsTight) {
  for (const auto& [d, capacity, kernels] :
       {std::tuple{1, 1000, 2}, std::tuple{1, 1 << 16, 2}, std::tuple{3, 4097, 1},
        std::tuple{9, 5000, 2}, std::tuple{50, 1024, 2}, std::tuple{1, 1, 2},
        std::tuple{1, 0, 2}}) {
    const auto c = static_cast<std::size_t>(capacity);
    const Mesh mesh = Mesh::Uniform(0.0, 1.0, std::max<std::size_t>(c, 1));
    std::mt19937 rng(5);
    std::string error;
    auto history = CreateHistoryConvolution(HistoryType::kFft,
                                            RandomSetup(d, c, kernels, &mesh, rng), &error);
    ASSERT_NE(history, nullptr) << error;
    const std::size_t allocated = FftHistoryAllocatedBytes(*history);
    const std::size_t estimate = EstimateHistoryBytes(HistoryType::kFft, d, c, kernels);
    EXPECT_GE(estimate, allocated) << "d " << d << " capacity " << c;
    // The rest is the allowance for FFTW's plans (~20 bytes per transform point).
    EXPECT_LE(static_cast<double>(estimate), 2.0 * static_cast<double>(allocated) + 1048576.0)
        << "d " << d << " capacity " << c;
  }
}

// Bytes malloc has handed out and not taken back (under ASan: its allocator's own count,
// FFTW's plans included); 0 without ASan, where the test measures the resident set.
std::size_t LiveHeapBytes() {
#ifdef FRODE_TEST_UNDER_ASAN
  return __sanitizer_get_current_allocated_bytes();
#else
  return 0;
#endif
}

std::size_t ResidentBytes() {
  std::ifstream statm("/proc/self/statm");
  std::size_t pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
}

TEST(FftHistoryEstimate, CoversTheResidentMemoryOfAFilledLargeHistoryWithItsPlans) {
  // 2^19 steps, scalar, ABM's two kernels (~60 MB): fill every step, since the big arrays
  // are only faulted in when first written; plans made here are counted too.
  const std::size_t capacity = std::size_t{1} << 19;
  const Mesh mesh = Mesh::Uniform(0.0, 1.0, capacity);
  std::mt19937 rng(9);
  HistorySetup setup = RandomSetup(1, capacity, 2, &mesh, rng);
  const std::size_t before = ResidentBytes();
  [[maybe_unused]] const std::size_t heap_before = LiveHeapBytes();  // read under ASan only
  std::string error;
  auto history = CreateHistoryConvolution(HistoryType::kFft, setup, &error);
  ASSERT_NE(history, nullptr) << error;
  Eigen::VectorXd g(1), out(1);
  for (std::size_t n = 0; n <= capacity; ++n) {
    history->Sum(0, out);
    history->Sum(1, out);
    g[0] = 1.0 / (1.0 + static_cast<double>(n));
    history->Append(g);
  }
  const std::size_t grown = ResidentBytes() - before;
#ifdef FRODE_TEST_UNDER_ASAN
  // Under ASan the resident set also holds the sanitizer's own memory: its shadow (1/8 of
  // every byte touched), its allocator's redzones and the quarantine that keeps freed
  // blocks resident: 266 MB here for ~60 MB that frode holds (measured with
  // /proc/self/smaps). What the estimate promises is checked against what was allocated:
  // the heap the allocator counts as live (FFTW's plans, the small arrays) plus the
  // history's arrays, the large ones being mmap'd past malloc (the small ones are counted
  // twice, which only makes the check stricter).
  const std::size_t held = LiveHeapBytes() - heap_before + FftHistoryAllocatedBytes(*history);
#else
  const std::size_t held = grown;
#endif
  EXPECT_GE(EstimateHistoryBytes(HistoryType::kFft, 1, capacity, 2), held);
  EXPECT_GT(grown, FftHistoryAllocatedBytes(*history) / 2);  // the fill did touch it
}

// ---- full solves: abm + fft against abm + direct ----

// Largest |y_fft - y_direct| over all points, relative to the largest |y_direct| of the
// same component. (Pointwise relative differences are ill-conditioned where y crosses
// zero or decays: there both strategies' rounding errors, of absolute size ~eps times the
// history sum, are divided by a tiny |y|. direct's own per-sum rounding error is 3-5x
// the fft strategy's; see docs/history.md.)
//
// N is even on purpose: ABM appends g_N after its last Sum, one more value than the
// capacity N the direct strategy allocates, and for odd N that write corrupts the heap
// (reported; direct.cc is not this test's to fix).
double SolveAndCompare(const CatalogProblem& problem, std::size_t num_steps) {
  SolverOptions options;
  options.scheme = SchemeType::kAbm;
  options.num_steps = num_steps;
  options.history = HistoryType::kDirect;
  const Solution direct = Solve(problem.problem, options);
  options.history = HistoryType::kFft;
  const Solution fft = Solve(problem.problem, options);
  EXPECT_TRUE(direct.IsUsable()) << direct.message;
  EXPECT_TRUE(fft.IsUsable()) << fft.message;
  if (!direct.IsUsable() || !fft.IsUsable()) return INFINITY;
  EXPECT_EQ(fft.y.cols(), direct.y.cols());
  if (fft.y.cols() != direct.y.cols()) return INFINITY;
  double worst = 0.0;
  for (Eigen::Index i = 0; i < direct.y.rows(); ++i) {
    const double scale = direct.y.row(i).cwiseAbs().maxCoeff();
    const double difference = (fft.y.row(i) - direct.y.row(i)).cwiseAbs().maxCoeff();
    worst = std::max(worst, scale > 0.0 ? difference / scale : difference);
  }
  return worst;
}

TEST(FftHistorySolve, RelaxationOfOrderOneHalfMatchesDirect) {
  EXPECT_LE(SolveAndCompare(MakeRelaxation(0.5, -1.0, 1.0, 0.0, 1.0), 4096), kTolerance);
}

TEST(FftHistorySolve, OscillatingRelaxationOfOrderOnePointSixMatchesDirect) {
  EXPECT_LE(SolveAndCompare(MakeRelaxation(1.6, -4.0, 1.0, 0.5, 5.0), 3000), kTolerance);
}

TEST(FftHistorySolve, StiffRelaxationMatchesDirect) {
  // lambda = -1e4 on [0, 1e-3]: h^0.8 |lambda| ~ 0.05 keeps explicit ABM stable.
  EXPECT_LE(SolveAndCompare(MakeRelaxation(0.8, -1e4, 1.0, 0.0, 1e-3), 4096), kTolerance);
}

TEST(FftHistorySolve, DiethelmBenchmarkMatchesDirect) {
  EXPECT_LE(SolveAndCompare(MakeDiethelm(0.5, 1.0), 2048), kTolerance);
}

TEST(FftHistorySolve, MultiOrderSystemMatchesDirect) {
  EXPECT_LE(SolveAndCompare(MakeMultiOrderPolynomial(0.6, 1.4, 1.0), 1500), kTolerance);
}

TEST(FftHistorySolve, TheMemoryGuardCountsTheFftHistory) {
  const CatalogProblem problem = MakeRelaxation(0.5, -1.0, 1.0, 0.0, 1.0);
  SolverOptions options;
  options.scheme = SchemeType::kAbm;
  options.history = HistoryType::kFft;
  options.num_steps = std::size_t{1} << 20;
  const std::size_t needed = EstimateSolveBytes(problem.problem, options);
  EXPECT_GE(needed, EstimateFftHistoryBytes(1, options.num_steps, 2));
  options.memory_limit_bytes = needed / 2;
  const Solution refused = Solve(problem.problem, options);
  EXPECT_EQ(refused.status, SolverStatus::kInsufficientMemory) << refused.message;
  EXPECT_NE(refused.message.find("'fft'"), std::string::npos) << refused.message;
}

}  // namespace
}  // namespace frode
