// Huge-page advice for the large arrays a solve writes once (memory.h): the kernel marks
// the advised range (VmFlags "hg" in /proc/self/smaps), and Solve() advises Solution::y.
#include <sys/mman.h>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "frode/solvers/memory.h"
#include "frode/solvers/solve.h"

namespace frode {
namespace {

constexpr std::uintptr_t kHugePage = std::uintptr_t{1} << 21;

bool TransparentHugePagesAvailable() {
  std::ifstream enabled("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string modes;
  return std::getline(enabled, modes) && modes.find("[never]") == std::string::npos;
}

// The VmFlags of the mapping holding `address`, from /proc/self/smaps; empty if not found.
std::string VmFlagsAt(const void* address) {
  const auto a = reinterpret_cast<std::uintptr_t>(address);
  std::ifstream smaps("/proc/self/smaps");
  std::string line;
  bool inside = false;
  while (std::getline(smaps, line)) {
    std::uintptr_t begin = 0, end = 0;
    char dash = 0;
    std::istringstream head(line);
    if (head >> std::hex >> begin >> dash >> end && dash == '-') {  // a mapping's first line
      inside = a >= begin && a < end;
      continue;
    }
    if (inside && line.rfind("VmFlags:", 0) == 0) return line;
  }
  return "";
}

bool MarkedHuge(const void* address) { return VmFlagsAt(address).find(" hg") != std::string::npos; }

// The first address past `p` on a 2 MiB boundary.
const char* NextHugeBoundary(const void* p) {
  return reinterpret_cast<const char*>((reinterpret_cast<std::uintptr_t>(p) + kHugePage - 1) &
                                       ~(kHugePage - 1));
}

TEST(AdviseHugePages, MarksTheWholeHugePagesInsideTheRange) {
  if (!TransparentHugePagesAvailable()) GTEST_SKIP() << "no transparent huge pages here";
  const std::size_t bytes = 16 * kHugePage;
  void* mapped = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  ASSERT_NE(mapped, MAP_FAILED);
  // From one byte in, so that the range never starts on a huge-page boundary.
  char* block = static_cast<char*>(mapped) + 1;
  EXPECT_FALSE(MarkedHuge(NextHugeBoundary(block) + kHugePage)) << VmFlagsAt(block);
  AdviseHugePages(block, bytes - 1);
  EXPECT_TRUE(MarkedHuge(NextHugeBoundary(block) + kHugePage)) << VmFlagsAt(block);
  // The partial page at the start is left alone (it may be shared with other blocks).
  EXPECT_FALSE(MarkedHuge(block)) << VmFlagsAt(block);
  munmap(mapped, bytes);
}

TEST(AdviseHugePages, IgnoresRangesWithoutAWholeHugePage) {
  char small[4096];
  AdviseHugePages(small, sizeof small);  // nothing to advise: must not fail or crash
  AdviseHugePages(nullptr, 0);
  SUCCEED();
}

TEST(AdviseHugePages, SolveAdvisesTheSolutionStorage) {
  if (!TransparentHugePagesAvailable()) GTEST_SKIP() << "no transparent huge pages here";
  // 1024 components x 1025 points = 8 MiB of y.
  const int d = 1024;
  const Problem problem = Problem::System(
      Eigen::VectorXd::Constant(d, 0.5), Eigen::VectorXd::Ones(d),
      [](double, const Eigen::VectorXd& y, Eigen::VectorXd& f) { f = -y; }, 0.0, 1.0);
  SolverOptions options;
  options.scheme = SchemeType::kAbm;
  options.history = HistoryType::kFft;
  options.num_steps = 1024;
  const Solution s = Solve(problem, options);
  ASSERT_EQ(s.status, SolverStatus::kSuccess) << s.message;
  ASSERT_EQ(s.y.cols(), 1025);
  EXPECT_TRUE(MarkedHuge(NextHugeBoundary(s.y.data()) + kHugePage)) << VmFlagsAt(s.y.data());
}

}  // namespace
}  // namespace frode
