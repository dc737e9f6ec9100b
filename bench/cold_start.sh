#!/usr/bin/env bash
# The first solve of a fresh process (issue 21): ABM + fft at 2^16 on D^0.5 y = -y, each
# run a new `frode solve` process. Reports the medians over the runs of
#   - the solve as the solver's stats measure it (stats.seconds of --json: wall time from
#     Solve()'s entry to its return, FFTW planning included);
#   - the whole process, wall (start to exit: loader, static init, solve, error_max, output)
#     and CPU (user + sys from getrusage, microseconds; a loaded machine inflates it far
#     less than wall);
#   - the same for `frode --version`, the process start alone (loader, static init, CLI);
# with the machine load (uptime) before and after, and the shared libraries the executable
# loads (ldd). With CALLGRIND=1 it also counts the instructions of one `frode --version` and
# one solve under valgrind's callgrind (user space, dynamic loader included; the solve in
# all and on its main thread, where the solve waits for what the fft history's planning
# threads have not finished): unlike times, these counts are the same on a loaded machine,
# so before/after comparisons hold at any load (the solve takes ~15 s under valgrind).
# Builds nothing.
#
#   bench/cold_start.sh BUILD_DIR [RUNS] [extra `frode solve` flags...]
#   CALLGRIND=1 bench/cold_start.sh BUILD_DIR [RUNS] [flags...]
#   BASELINE=OTHER_BUILD_DIR bench/cold_start.sh BUILD_DIR [RUNS] [flags...]
#   MAIN_THREAD=1 bench/cold_start.sh BUILD_DIR [RUNS] [flags...]
#
# MAIN_THREAD=1 also reports the CPU time of each solve process's main thread (an
# LD_PRELOAD shim, bench/main_thread_cpu.c, compiled with cc into a temporary folder): the
# fft history plans on other threads, so on a free second core the main thread's CPU is
# the process's critical path, and unlike wall time it can be measured under load.
#
# BASELINE interleaves the runs of another build's frode (e.g. main's) with this one's, run
# by run, so that both see the same load: the before/after comparison on a shared machine.
#
# e.g. `bench/cold_start.sh build 21 --no-error-max`, or with FRODE_FFTW_WISDOM= (empty) in
# the environment to measure the process without the build's FFTW wisdom (plain
# FFTW_ESTIMATE planning, the same plans).
set -euo pipefail

if [[ $# -lt 1 ]]; then
  echo "usage: $0 BUILD_DIR [RUNS] [extra frode solve flags...]" >&2
  exit 2
fi
build_dir=$1
runs=${2:-11}
shift $(( $# >= 2 ? 2 : 1 ))
frode="$build_dir/cli/frode"
[[ -x "$frode" ]] || { echo "$0: $frode not found; build it first: cmake --build $build_dir --target frode" >&2; exit 2; }

echo "command: $frode solve --problem relaxation --alpha 0.5 --scheme abm --history fft --h 2^-16 --json $*"
echo "FRODE_FFTW_WISDOM: ${FRODE_FFTW_WISDOM-(unset: the build tree file)}"
binaries=("$frode")
if [[ -n "${BASELINE:-}" ]]; then
  [[ -x "$BASELINE/cli/frode" ]] || { echo "$0: BASELINE=$BASELINE has no cli/frode" >&2; exit 2; }
  binaries+=("$BASELINE/cli/frode")
  echo "baseline: $BASELINE/cli/frode, its runs interleaved with these"
fi
shim_dir=""
if [[ "${MAIN_THREAD:-0}" == 1 ]]; then
  shim_dir=$(mktemp -d)
  trap 'rm -rf "$shim_dir"' EXIT
  cc -O2 -shared -fPIC "$(dirname "$0")/main_thread_cpu.c" -o "$shim_dir/main_thread_cpu.so"
fi
echo "load before: $(uptime)"
SHIM_DIR="$shim_dir" python3 - "$runs" "${#binaries[@]}" "${binaries[@]}" "$@" <<'EOF_PY'
import json, os, resource, statistics, subprocess, sys, time

runs, count = int(sys.argv[1]), int(sys.argv[2])
binaries, extra = sys.argv[3:3 + count], sys.argv[3 + count:]

shim = os.environ["SHIM_DIR"]
def run(command, env=None):
    """Wall and CPU seconds of one child process, and its stdout."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    out = subprocess.run(command, check=True, stdout=subprocess.PIPE, env=env).stdout
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu, out

# Alternating the binaries run by run gives each the same share of the machine's load.
start_only = {b: [] for b in binaries}
solves = {b: [] for b in binaries}
main_thread = {b: [] for b in binaries}
for _ in range(runs):
    for frode in binaries:
        start_only[frode].append(run([frode, "--version"])[:2])
        env = None
        if shim:
            record = os.path.join(shim, "main_thread.txt")
            env = dict(os.environ, LD_PRELOAD=os.path.join(shim, "main_thread_cpu.so"),
                       FRODE_MAIN_THREAD_OUT=record)
        wall, cpu, out = run([frode, "solve", "--problem", "relaxation", "--alpha", "0.5",
                              "--scheme", "abm", "--history", "fft", "--h", "2^-16",
                              "--json"] + extra, env)
        solves[frode].append((json.loads(out)["stats"]["seconds"], wall, cpu))
        if shim:
            with open(record) as f:
                main_thread[frode].append(float(f.read().split()[0]))
            os.remove(record)

med = lambda rows, i: statistics.median(r[i] for r in rows)
for frode in binaries:
    s, v = solves[frode], start_only[frode]
    print(f"{frode}: runs {runs}")
    print(f"  solve (stats.seconds, wall)   median {1e3 * med(s, 0):7.1f} ms")
    print(f"  frode solve process           median {1e3 * med(s, 1):7.1f} ms wall, "
          f"{1e3 * med(s, 2):6.1f} ms CPU")
    if main_thread[frode]:
        print(f"  frode solve main thread       median "
              f"{statistics.median(main_thread[frode]):6.1f} ms CPU")
    print(f"  frode --version (start only)  median {1e3 * med(v, 0):7.1f} ms wall, "
          f"{1e3 * med(v, 1):6.1f} ms CPU")
EOF_PY
for b in "${binaries[@]}"; do echo "shared libraries loaded by $b (ldd): $(ldd "$b" | wc -l)"; done
if [[ "${CALLGRIND:-0}" == 1 ]]; then
  count() { valgrind --tool=callgrind --callgrind-out-file=/dev/null "$@" 2>&1 >/dev/null |
            sed -n 's/.*Collected : //p'; }
  # The solve per thread: the main thread's count is the critical path when the fft
  # history's planning runs on other threads (a second core), the total is all the work.
  count_threads() {
    local dir; dir=$(mktemp -d)
    valgrind --tool=callgrind --separate-threads=yes --callgrind-out-file="$dir/cg" "$@" \
      >/dev/null 2>&1
    local main total=0 n
    main=$(sed -n 's/^summary: //p' "$dir/cg-01")
    for f in "$dir"/cg-*; do n=$(sed -n 's/^summary: //p' "$f"); total=$(( total + n )); done
    echo "$total (main thread $main, $(ls "$dir"/cg-* | wc -l) threads)"
    rm -rf "$dir"
  }
  for b in "${binaries[@]}"; do
    echo "instructions (callgrind), $b: --version $(count "$b" --version), solve" \
         "$(count_threads "$b" solve --problem relaxation --alpha 0.5 --scheme abm --history fft \
                --h 2^-16 --json "$@")"
  done
fi
echo "load after:  $(uptime)"
