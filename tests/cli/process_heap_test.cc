// The heap setup of the `frode` executable (cli/process_heap.h). Each test runs in a child
// process (EXPECT_EXIT): the settings are process-wide and must not leak into other tests.
#include "frode/cli/process_heap.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace frode::cli {
namespace {

// The /proc/self/smaps entry of the mapping that holds `address`: its header line and its
// THPeligible flag (1: transparent huge pages may back it).
struct Mapping {
  std::string header;
  int thp_eligible = -1;
};

Mapping MappingOf(const void* address) {
  const auto a = reinterpret_cast<std::uintptr_t>(address);
  std::ifstream smaps("/proc/self/smaps");
  Mapping found;
  bool inside = false;
  for (std::string line; std::getline(smaps, line);) {
    std::uintptr_t lo = 0, hi = 0;
    char dash = 0;
    std::istringstream head(line);
    if (head >> std::hex >> lo >> dash >> hi && dash == '-' && line.find(':') > 20) {
      inside = lo <= a && a < hi;
      if (inside) found.header = line;
      continue;
    }
    if (inside && line.rfind("THPeligible:", 0) == 0) found.thp_eligible = std::stoi(line.substr(12));
  }
  return found;
}

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitizerAllocator = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
constexpr bool kSanitizerAllocator = true;
#else
constexpr bool kSanitizerAllocator = false;
#endif
#else
constexpr bool kSanitizerAllocator = false;
#endif

// Skips where the setup cannot apply; runs each child as a fresh process (threadsafe death
// tests re-execute the test binary), so its heap is a new process's, not this one's.
#define FRODE_REQUIRE_GLIBC_HEAP()                                                     \
  do {                                                                                 \
    if (kSanitizerAllocator) GTEST_SKIP() << "the sanitizer's allocator ignores mallopt"; \
    if (!TransparentHugePagesAvailable()) GTEST_SKIP() << "transparent huge pages are off"; \
    GTEST_FLAG_SET(death_test_style, "threadsafe");                                    \
  } while (0)

bool TransparentHugePagesAvailable() {
  std::ifstream enabled("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string modes;
  std::getline(enabled, modes);
  return !modes.empty() && modes.find("[never]") == std::string::npos;
}

// Fails the child with a message on stderr (EXPECT_EXIT matches it).
[[noreturn]] void Fail(const std::string& why) {
  std::cerr << why << std::endl;
  std::_Exit(1);
}

void* volatile sink = nullptr;  // keeps the allocations from being elided

TEST(ProcessHeap, ArraysOfASolveComeFromTheAdvisedHeap) {
  FRODE_REQUIRE_GLIBC_HEAP();
  EXPECT_EXIT(
      {
        ::unsetenv("GLIBC_TUNABLES");
        const HeapSetup setup = UseHugePageHeap();
        if (!setup.configured) Fail("mallopt refused the settings");
        // The top pad less the spacer's alignment: at least 30 MiB advised.
        if (setup.huge_page_bytes < (std::size_t{30} << 20))
          Fail("advised only " + std::to_string(setup.huge_page_bytes) + " bytes");
        // 1 MiB: glibc's default gives it its own mmap, the setup the advised heap.
        void* array = std::malloc(std::size_t{1} << 20);
        sink = array;
        const Mapping m = MappingOf(array);
        if (m.header.find("[heap]") == std::string::npos)
          Fail("a 1 MiB array is not in the heap: " + m.header);
        if (m.thp_eligible != 1) Fail("its mapping is not eligible for huge pages: " + m.header);
        std::free(array);
        std::_Exit(0);
      },
      ::testing::ExitedWithCode(0), "");
}

// Minor page faults of one `frode solve` process (wait4's rusage), `tunables` in its
// GLIBC_TUNABLES (empty: unset).
long FaultsOfASolve(const char* tunables) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (*tunables != 0) {
      ::setenv("GLIBC_TUNABLES", tunables, 1);
    } else {
      ::unsetenv("GLIBC_TUNABLES");
    }
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(null, 2);
    ::execl(FRODE_BINARY, FRODE_BINARY, "solve", "--problem", "relaxation", "--alpha", "0.5",
            "--scheme", "abm", "--history", "fft", "--h", "2^-16", "--no-error-max",
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  struct rusage usage {};
  if (pid < 0 || ::wait4(pid, &status, 0, &usage) != pid || !WIFEXITED(status) ||
      WEXITSTATUS(status) != 0)
    return -1;
  return usage.ru_minflt;
}

// The executable sets its heap up (cli/frode_main.cc): a solve of 2^16 steps, whose mesh,
// weight tables and solution are ~3.5 MB written once, faults ~1700 times with glibc's
// defaults and ~1000 times with the setup. The margin is half that difference.
TEST(ProcessHeap, TheFrodeExecutableFaultsInItsArraysByHugePages) {
  FRODE_REQUIRE_GLIBC_HEAP();
  const long defaults = FaultsOfASolve("glibc.malloc.check=0");
  const long set_up = FaultsOfASolve("");
  ASSERT_GT(defaults, 0) << "frode solve failed";
  ASSERT_GT(set_up, 0) << "frode solve failed";
  EXPECT_LT(set_up, defaults - 300) << "with glibc's defaults " << defaults << " faults";
}

TEST(ProcessHeap, TheUsersMallocTunablesStand) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        ::setenv("GLIBC_TUNABLES", "glibc.malloc.check=0", 1);
        const HeapSetup setup = UseHugePageHeap();
        if (setup.configured || setup.huge_page_bytes != 0) Fail("the settings were applied");
        std::_Exit(0);
      },
      ::testing::ExitedWithCode(0), "");
}

}  // namespace
}  // namespace frode::cli
