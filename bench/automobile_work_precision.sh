#!/bin/sh
# The work-precision diagram of the automobile's continuous loop (docs/automobile.md,
# "Work-precision"): runs bench/automobile_work_precision (or reads its CSV) and draws the
# largest error and the error at T against the steps, uniform against adaptive.
#
#   bench/automobile_work_precision.sh [BUILD_DIR] [OUT.png] [CSV]
#
# With CSV given the runs are not repeated. Extra arguments for the program go in
# WP_ARGS (default "--T 50 --reference-h 1e-5 --tightest-rtol 1e-7 --atol 1e-10").
set -eu
build=${1:-build}
png=${2:-docs/img/automobile-work-precision.png}
csv=${3:-}
if [ -z "$csv" ]; then
  csv=$(mktemp)
  # shellcheck disable=SC2086
  "$build/bench/automobile_work_precision" ${WP_ARGS:---T 50 --reference-h 1e-5 --tightest-rtol 1e-7 --atol 1e-10} --csv "$csv"
fi
gnuplot <<GP
set terminal pngcairo size 1000,480
set output '$png'
set datafile separator ','
set logscale xy
set format y '10^{%L}'
set format x '10^{%L}'
set xlabel 'steps (accepted + rejected)'
set key bottom left
set grid
set multiplot layout 1,2 title 'Automobile continuous loop, T = 50: error in x_e against a uniform reference (h = 1e-5)'
set ylabel 'max error over the run'
plot '$csv' using (strcol(1) eq 'uniform' ? \$3 + \$4 : 1/0):5 with linespoints pt 7 title 'uniform h = 1e-2 .. 1e-4', \
     '' using (strcol(1) eq 'adaptive' ? \$3 + \$4 : 1/0):5 with linespoints pt 5 title 'adaptive rtol = 1e-3 ..'
set ylabel 'error at T'
plot '$csv' using (strcol(1) eq 'uniform' ? \$3 + \$4 : 1/0):6 with linespoints pt 7 title 'uniform', \
     '' using (strcol(1) eq 'adaptive' ? \$3 + \$4 : 1/0):6 with linespoints pt 5 title 'adaptive'
unset multiplot
GP
echo "wrote $png"
