#ifndef FRODE_SOLVERS_MEMORY_H_
#define FRODE_SOLVERS_MEMORY_H_

#include <cstddef>
#include <string>

namespace frode {

// Memory the machine can give a new allocation now: MemAvailable from /proc/meminfo
// (0 when it cannot be read, in which case no limit is enforced).
std::size_t AvailableMemoryBytes();

// Asks the kernel to back the whole 2 MiB pages inside [data, data + bytes) with
// transparent huge pages when they are first touched (Linux madvise(MADV_HUGEPAGE); a no-op
// elsewhere, below 2 MiB, or when the advice is refused). For large arrays that are written
// once, such as Solution::y: on a VM every 4 KiB page fault costs microseconds
// (docs/performance.md, "Large implicit systems"), 512 times fewer faults is most of the
// first-touch cost. Call it before the first write; the contents are not changed.
void AdviseHugePages(void* data, std::size_t bytes);

// "1.5 GiB", "320 MiB", "12 KiB": for messages.
std::string FormatBytes(std::size_t bytes);

}  // namespace frode

#endif  // FRODE_SOLVERS_MEMORY_H_
