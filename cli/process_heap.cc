#include "frode/cli/process_heap.h"

#include <cstdint>
#include <cstdlib>
#include <cstring>

#if defined(__GLIBC__) && defined(__linux__)
#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>
#define FRODE_GLIBC_HEAP 1
#endif

namespace frode::cli {
namespace {

constexpr std::size_t kHugePage = std::size_t{2} << 20;
constexpr std::size_t kMmapThreshold = std::size_t{64} << 20;
constexpr std::size_t kTopPad = std::size_t{32} << 20;
constexpr std::size_t kTrimThreshold = std::size_t{128} << 20;

// glibc's chunk header (prev_size, size) and the least spacer worth placing.
constexpr std::size_t kChunkHeader = 2 * sizeof(std::size_t);
constexpr std::size_t kMinSpacer = 4096;

// The spacer below (volatile: a malloc whose result is never read may be elided).
void* volatile spacer = nullptr;

}  // namespace

HeapSetup UseHugePageHeap() {
  HeapSetup setup;
#ifdef FRODE_GLIBC_HEAP
  // Malloc settings of the user's own (GLIBC_TUNABLES=glibc.malloc.*) win over these.
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  if (tunables != nullptr && std::strstr(tunables, "glibc.malloc.") != nullptr) return setup;
  if (mallopt(M_MMAP_THRESHOLD, static_cast<int>(kMmapThreshold)) != 1) return setup;
  mallopt(M_TOP_PAD, static_cast<int>(kTopPad));
  mallopt(M_TRIM_THRESHOLD, static_cast<int>(kTrimThreshold));
  setup.configured = true;
#ifdef MADV_HUGEPAGE
  // A 2 MiB range gets a huge page at its first fault only if none of its 4 KiB pages has
  // been touched, and glibc writes a chunk header wherever the heap's top begins. So the
  // top is moved to a huge-page boundary first: a spacer chunk, kept for the process's
  // life and never touched beyond its header, fills the heap from the top's start
  // (mallinfo2().keepcost is the top chunk's size, the top ends at the break) up to 16
  // bytes below the boundary, where the new top's header goes. Its request grows the heap
  // by itself and the top pad; then what lies above the boundary is advised.
  const auto brk = reinterpret_cast<std::uintptr_t>(sbrk(0));
  if (brk == static_cast<std::uintptr_t>(-1)) return setup;
  const std::uintptr_t top = brk - mallinfo2().keepcost;
  const std::uintptr_t boundary = (top + kMinSpacer + kHugePage - 1) & ~(kHugePage - 1);
  spacer = std::malloc(boundary - top - kChunkHeader - sizeof(std::size_t));
  const auto end = reinterpret_cast<std::uintptr_t>(sbrk(0)) & ~(kHugePage - 1);
  if (spacer == nullptr || end <= boundary) return setup;
  if (madvise(reinterpret_cast<void*>(boundary), end - boundary, MADV_HUGEPAGE) == 0)
    setup.huge_page_bytes = end - boundary;
#endif
#endif
  return setup;
}

}  // namespace frode::cli
