#!/usr/bin/env python3
"""Which columns of one shared ring the fft history's inputs and future contributions need.

The fft history (solvers/history/fft.cc) keeps the inputs g_j still to be read in a ring of
G columns and the pending contributions to outputs n in a ring of F columns. This walks the
block schedule (squares completed at m feed outputs [m, m + L), L the lowest set bit of m,
the top square split in halves when C + 1 - L_top <= 2; the near-diagonal sums read
[n - n % r, n)) and reports the most columns live at once and, for one array of U columns holding g_j in column j % U and
output n in column n % U, how many (input, output) pairs would need one column at the same
time. A pair that only touches (the input's last read is the square that first writes the
output) is fine if that square gathers its inputs before it writes its outputs.

  bench/fft_ring_liveness.py CAPACITY BASE_BLOCK U [U ...]
  e.g. bench/fft_ring_liveness.py 4097 32 2048 2050   (heat: N = 2^12, r = 32)
"""
import sys


def schedule(capacity, base):
    blocks = []
    block = base
    while block <= capacity:
        blocks.append(block)
        block *= 2
    top = blocks[-1] if blocks else 0
    split_top = len(blocks) >= 2 and capacity + 1 - top <= 2
    last_read = [-1] * (capacity + 1)
    first_write = [None] * (capacity + 1)

    def square(m, lo, hi, outputs):
        for j in range(lo, hi):
            last_read[j] = max(last_read[j], m)
        for n in outputs:
            if first_write[n] is None or first_write[n] > m:
                first_write[n] = m

    for m in range(base, capacity + 1, base):
        size = m & -m
        if split_top and m == top:
            square(m, top // 2, top, range(top, capacity + 1))
            continue
        square(m, m - size, m, range(m, min(m + size, capacity + 1)))
        if split_top and 2 * m == top:
            square(m, 0, top // 2, range(top, capacity + 1))
    for n in range(capacity + 1):
        for j in range(n - n % base, n):
            last_read[j] = max(last_read[j], n)
    return last_read, first_write


def main():
    if len(sys.argv) < 4:
        print(__doc__.strip().splitlines()[-2].strip(), file=sys.stderr)
        return 2
    capacity, base = int(sys.argv[1]), int(sys.argv[2])
    last_read, first_write = schedule(capacity, base)
    live = max(sum(1 for j in range(t) if last_read[j] > t) +
               sum(1 for n in range(t, capacity + 1)
                   if first_write[n] is not None and first_write[n] <= t)
               for t in range(capacity + 1))
    print(f"capacity {capacity}, r {base}: at most {live} columns live at once")
    for ring in map(int, sys.argv[3:]):
        clashes = touching = 0
        for n in range(capacity + 1):
            if first_write[n] is None:
                continue
            for j in range(n % ring, n, ring):  # inputs sharing output n's column
                if last_read[j] < first_write[n]:
                    continue
                if last_read[j] == first_write[n]:
                    touching += 1
                else:
                    clashes += 1
        print(f"U = {ring}: {clashes} clashing pairs, {touching} touching (in place)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
