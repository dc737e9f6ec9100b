#ifndef FRODE_CLI_PROCESS_HEAP_H_
#define FRODE_CLI_PROCESS_HEAP_H_

#include <cstddef>

namespace frode::cli {

// What UseHugePageHeap did.
struct HeapSetup {
  bool configured = false;           // glibc's malloc took the settings below
  std::size_t huge_page_bytes = 0;   // of the heap advised for transparent huge pages
};

// Sets the process's malloc up for a solve's arrays, once, at the start of `frode`'s main.
//
// Why: on the virtual machines frode is measured on a page fault costs ~10 us (the trap,
// not the page), and a fresh process's solve faults in every array it writes: the mesh,
// the weight tables, FFTW's twiddle factors, ~1300 faults for ABM + fft at 2^16, about a
// third of that solve's time (docs/performance.md, "The heap of a fresh process"). glibc
// gives each array above 128 KiB its own mmap, 4 KiB pages, faulted one by one.
//
// What: arrays up to 64 MiB come from the main heap (M_MMAP_THRESHOLD), which grows 32 MiB
// at a time (M_TOP_PAD) and is not trimmed below 128 MiB (M_TRIM_THRESHOLD), and the
// heap's first 32 MiB are advised for transparent huge pages (MADV_HUGEPAGE): one fault
// per 2 MiB. For the main thread's arrays this is what GLIBC_TUNABLES=
// glibc.malloc.mmap_threshold=67108864:glibc.malloc.top_pad=33554432:glibc.malloc.hugetlb=1
// does, which a program using the library can set in its environment (docs/library.md);
// that tunable also covers the threads' arenas (FFTW's planner threads), which no mallopt
// reaches. M_ARENA_MAX = 1 would put the threads in the main heap too, but then the fft
// history's threads and the solve's thread contend for one lock (heat: 0.3 s more).
//
// Not done when GLIBC_TUNABLES sets any glibc.malloc tunable: the user's settings stand
// (e.g. GLIBC_TUNABLES=glibc.malloc.check=0, a no-op, runs frode with glibc's defaults).
//
// Costs: up to ~32 MiB of address space, resident only where touched, in 2 MiB steps;
// memory freed stays with the process up to 128 MiB (a `frode` process is one command).
// Elsewhere than glibc on Linux it does nothing and returns configured = false.
HeapSetup UseHugePageHeap();

}  // namespace frode::cli

#endif  // FRODE_CLI_PROCESS_HEAP_H_
