#!/usr/bin/env python3
"""The reference table of tests/special/reciprocal_gamma_test.cc: 1/Gamma(x) by mpmath at
40 digits, as the double nearest to it plus the double nearest to the rest (hi + lo), for
random x in each branch of internal::ReciprocalGammaFast and next to its poles, integers
and branch ends. Prints the rows to stdout (paste them into the test)."""
import mpmath as mp
import random
mp.mp.dps = 40
random.seed(2026)
xs = []
xs += [random.uniform(-8, 8) for _ in range(160)]
xs += [random.uniform(8, 140) for _ in range(90)]
xs += [random.uniform(-140, -8) for _ in range(90)]
# next to the poles and integers, at the branch ends
for k in (0, 1, 2, 7, 8, 9, 30, 139):
    for d in (1e-9, 3e-6, 0.01, 0.49):
        xs += [-k - d, -k + d] if k > 0 else [d, -d]
xs += [1.0, 2.0, 0.5, 7.999999999999999, 8.0, 8.000000000000002, 139.99999999999997, 140.0, -7.999999999999999, -8.000000000000002, -140.0 + 1e-12, 1e-300, -1e-300]
xs = sorted(set(xs))
lines = []
for x in xs:
    r = mp.rgamma(mp.mpf(x))
    hi = float(r); lo = float(r - mp.mpf(hi))
    lines.append('    {%r, %r, %r},' % (x, hi, lo))
print('\n'.join(lines))
