// fork() while another thread plans FFTs (solvers/fft/real_fft.cc, ForkGuard): the child
// must plan the same lengths itself and exit normally. Without the fork handlers it would
// wait forever, on the planner lock or a length "in flight" held by a thread it does not
// have, or at exit on the background planner it was copied with; the parent bounds the wait
// and kills a child that hangs.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "frode/solvers/fft/real_fft.h"

namespace frode::fft {
namespace {

// Lengths no other test plans (odd * powers of two; each test its own odd factor, so that
// in one process the second test's planner still has work), long enough together that a
// fork right after the planning starts meets it under way. A planner thread that has
// nothing to do exits at once, and a fork during its exit's free() can deadlock the
// child inside the sanitizers' allocator (clang 14's ASan does not lock it for fork).
std::vector<std::size_t> UnusualLengths(std::size_t odd) {
  std::vector<std::size_t> lengths;
  for (int k = 6; k <= 13; ++k) lengths.push_back(odd << k);
  return lengths;
}

// In the child: every length planned and one transform checked, then a normal exit (static
// destructors included). Exit code 0 when all went well.
[[noreturn]] void PlanEverythingAndExit(const std::vector<std::size_t>& lengths) {
  for (std::size_t length : lengths) CachedRealFftPlan(length, Placement::kInPlace);
  const std::size_t n = lengths.front();
  AlignedDoubles x(n + 2);
  for (std::size_t i = 0; i < n; ++i) x.data()[i] = 1.0;
  CachedRealFftPlan(n, Placement::kInPlace).Forward(x.data(), x.data());
  std::exit(std::abs(x.data()[0] - static_cast<double>(n)) < 1e-9 ? 0 : 3);
}

// Waits up to `seconds` for the child; kills it if it is still running then.
int WaitBounded(pid_t child, double seconds) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  int status = 0;
  while (std::chrono::steady_clock::now() < deadline) {
    if (waitpid(child, &status, WNOHANG) == child) return status;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  kill(child, SIGKILL);
  waitpid(child, &status, 0);
  return -1;
}

void ExpectChildPlansAndExits(pid_t child) {
  ASSERT_GE(child, 0) << "fork failed";
  const int status = WaitBounded(child, 60.0);
  ASSERT_NE(status, -1) << "the child hung: killed after 60 s";
  ASSERT_TRUE(WIFEXITED(status)) << "the child ended by a signal";
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

TEST(FftFork, AChildForkedWhileAThreadPlansPlansAndExits) {
  const std::vector<std::size_t> lengths = UnusualLengths(105);  // 3 5 7
  std::atomic<bool> started{false};
  std::thread planner([&] {
    started = true;
    for (std::size_t length : lengths) CachedRealFftPlan(length, Placement::kInPlace);
  });
  while (!started) std::this_thread::yield();
  const pid_t child = fork();
  if (child == 0) PlanEverythingAndExit(lengths);
  planner.join();
  ExpectChildPlansAndExits(child);
  // The parent's cache is whole: every length is there, planned once.
  for (std::size_t length : lengths) EXPECT_TRUE(HasCachedRealFftPlan(length, Placement::kInPlace));
}

TEST(FftFork, AChildForkedDuringBackgroundPlanningPlansAndExits) {
  const std::vector<std::size_t> lengths = UnusualLengths(165);  // 3 5 11
  PlanInBackground(lengths, Placement::kInPlace);
  // Forked once the thread is under way, with the larger lengths still to come.
  while (!HasCachedRealFftPlan(lengths.front(), Placement::kInPlace)) std::this_thread::yield();
  const pid_t child = fork();
  if (child == 0) PlanEverythingAndExit(lengths);
  ExpectChildPlansAndExits(child);
}

}  // namespace
}  // namespace frode::fft
