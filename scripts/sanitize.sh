#!/usr/bin/env bash
# The sanitizer and fuzz stages (docs/reliability.md, "Sanitizers"), one command:
#
#   scripts/sanitize.sh [stage ...]     stages: asan tsan fuzz (default: all three)
#
#   asan  clang, -DFRODE_SANITIZE=address,undefined: the library, the frode binary and
#         every test binary, the whole ctest suite but the long accuracy sweeps
#         (FRODE_SANITIZE_EXCLUDE), with leak checking. The tree is configured with
#         -DFRODE_BUILD_FUZZERS=ON, so its libraries also carry libFuzzer's coverage
#         instrumentation and the fuzz stage links its harnesses against them instead of
#         compiling the libraries a second time (about 4 of the fuzz stage's 8 minutes).
#   tsan  clang, -DFRODE_SANITIZE=thread, the binary frode_tsan_tests (only the test files
#         that define them): the threaded paths (FRODE_TSAN_TESTS): parallel
#         solves with every scheme and history, the fft history's planner thread
#         (FftPlanAhead), the automobile robustness grid and loops on
#         threads, the tuner's parallel scenarios.
#   fuzz  clang, in the asan stage's tree (ASan + UBSan + coverage): every fuzz/<name>_fuzzer.cc
#         (target <name>_fuzzer, binary <build>/fuzz/<name>_fuzzer, seed corpus
#         fuzz/corpus/<name>/) runs FRODE_FUZZ_SECONDS (45) from a copy of its corpus,
#         one harness per core side by side (each is a single process on one core, so two
#         cores run two for the same seconds each), with libFuzzer's seed FRODE_FUZZ_SEED
#         (1): the same mutations on every CI run, so
#         a red run is reproducible and a green one is not luck. Exploratory runs that look
#         further: FRODE_FUZZ_SEED=0 (a random seed) and a longer FRODE_FUZZ_SECONDS.
#
# Installs what is missing (scripts/install-deps.sh plus clang 14 and its sanitizer and
# libFuzzer runtimes). Builds go to build-sanitize/asan (asan and fuzz) and
# build-sanitize/tsan (FRODE_SANITIZE_ROOT overrides).
# Exits non-zero if any stage finds anything; prints each stage's time.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
root="${FRODE_SANITIZE_ROOT:-$here/build-sanitize}"
jobs="$(nproc 2>/dev/null || echo 2)"
fuzz_seconds="${FRODE_FUZZ_SECONDS:-45}"
fuzz_seed="${FRODE_FUZZ_SEED:-1}"
# Accuracy sweeps whose work is the same arithmetic as their shorter siblings: h down to
# 2^-16; soe against direct over every convolution-quadrature rule (each rule's soe sum is
# checked by RulesAndOrders/SoeKernels.*); the catalog's order fits on the 5-, 8- and
# 15-component linear and heat systems (the 3-component ones run, through the same code).
# Seconds in Release, minutes under ASan (~100 s of the stage's wall time).
exclude="${FRODE_SANITIZE_EXCLUDE:-^(Flmm\.HalfOrderRelaxationAtTwoToTheMinusSixteen|SoeKernels\.ConvolutionQuadratureMatchesDirect)$|^AllSchemes/CatalogOrder\.FittedOrderMatchesExpectedOrder/[a-z0-9_]+_(linear_system|heat)_(5|8|15)( |$)}"
tsan_tests="${FRODE_TSAN_TESTS:-^(ThreadSafety\..*|FftPlanAhead\..*|DelaySolve\.ConcurrentSolvesOfOneProblemGiveTheSerialResult|AutomobileSimulate\.RunsOnSeveralThreadsWithIdenticalResults|AutomobileSampled\.PaperClaimsHoldAtTheBoxCornersAndCentre|TuningProblem\..*|TuneAutomobile\..*)$}"

stages=("$@")
[ ${#stages[@]} -gt 0 ] || stages=(asan tsan fuzz)
for s in "${stages[@]}"; do
  case "$s" in asan|tsan|fuzz) ;; *) echo "sanitize: unknown stage '$s' (asan, tsan, fuzz)" >&2; exit 2;; esac
done

bash "$here/scripts/install-deps.sh" clang-14 libclang-rt-14-dev llvm-14

export CC=clang-14 CXX=clang++-14
symbolizer="$(command -v llvm-symbolizer-14 || command -v llvm-symbolizer || true)"
# Every finding is fatal; leaks are checked at every exit (the default on Linux, said here).
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:detect_stack_use_after_return=1:strict_init_order=1:check_initialization_order=1${symbolizer:+:external_symbolizer_path=$symbolizer}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${symbolizer:+:external_symbolizer_path=$symbolizer}"
# The GiNaC/CLN suppression (docs/reliability.md) must not print its statistics on stderr.
export LSAN_OPTIONS="print_suppressions=0"
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1${symbolizer:+:external_symbolizer_path=$symbolizer}"

configure() {  # configure <dir> <cmake args...>
  local dir="$1"; shift
  mkdir -p "$dir"
  cmake -S "$here" -B "$dir" -DCMAKE_BUILD_TYPE=Release -DFRODE_BUILD_BENCHMARKS=OFF "$@" > "$dir.configure.log" 2>&1 ||
    { cat "$dir.configure.log"; return 1; }
}

# ASan + UBSan with libFuzzer's coverage (-fsanitize=fuzzer-no-link): one tree for the
# suite and the harnesses.
asan_dir="$root/asan"
configure_asan() {
  configure "$asan_dir" -DFRODE_SANITIZE=address,undefined -DFRODE_BUILD_FUZZERS=ON
}

stage_asan() {
  local dir="$asan_dir"
  configure_asan
  cmake --build "$dir" -j "$jobs"
  ctest --test-dir "$dir" --output-on-failure -j "$jobs" --timeout 1800 -E "$exclude"
}

stage_tsan() {
  local dir="$root/tsan"
  # frode_tsan_tests: only the test files that define these tests (tests/CMakeLists.txt).
  configure "$dir" -DFRODE_SANITIZE=thread -DFRODE_TSAN_TESTS="$tsan_tests"
  cmake --build "$dir" -j "$jobs" --target frode_tsan_tests
  tsan_check_patterns "$dir"
  ctest --test-dir "$dir" --output-on-failure -j "$jobs" --timeout 1800 -R "$tsan_tests"
}

# Every alternative of FRODE_TSAN_TESTS must name at least one test of frode_tsan_tests: a
# threaded test whose file is not in that binary would otherwise drop out of the stage
# unnoticed. (A pattern not of the form ^(a|b|...)$ is checked as a whole.)
tsan_check_patterns() {
  local dir="$1" inner alt patterns=() patterns_checked=()
  if [[ "$tsan_tests" =~ ^\^\(([^()]*)\)\$$ ]]; then
    inner="${BASH_REMATCH[1]}"
    IFS='|' read -r -a patterns <<< "$inner"
    for alt in "${patterns[@]}"; do patterns_checked+=("^($alt)\$"); done
  else
    patterns_checked=("$tsan_tests")
  fi
  for alt in "${patterns_checked[@]}"; do
    if ! ctest --test-dir "$dir" -N -R "$alt" | grep -Eq 'Total Tests: [1-9]'; then
      echo "sanitize: tsan: FRODE_TSAN_TESTS pattern '$alt' matches no test of frode_tsan_tests" \
           "(add its file to frode_tsan_tests in tests/CMakeLists.txt)" >&2
      return 1
    fi
  done
}

stage_fuzz() {
  local harnesses=()
  local f
  for f in "$here"/fuzz/*_fuzzer.cc; do
    [ -e "$f" ] && harnesses+=("$(basename "$f" _fuzzer.cc)")
  done
  if [ ${#harnesses[@]} -eq 0 ]; then
    echo "sanitize: fuzz: no fuzz/<name>_fuzzer.cc harness in this tree; stage skipped"
    return 0
  fi
  # After the asan stage the harnesses are built already and this is a no-op.
  local dir="$asan_dir"
  configure_asan
  local targets=()
  for f in "${harnesses[@]}"; do targets+=("${f}_fuzzer"); done
  cmake --build "$dir" -j "$jobs" --target "${targets[@]}"
  # The harnesses run $jobs at a time, each on its own core for its full FRODE_FUZZ_SECONDS
  # (a harness is one single-threaded process: run one after the other, the second core
  # idled for the whole stage). Each run's output goes to its own log, printed when its
  # wave ends, so the logs do not interleave.
  mkdir -p "$dir/artifacts" "$dir/fuzz-logs"
  local wave=() failed=0
  for f in "${harnesses[@]}"; do
    wave+=("$f")
    if [ ${#wave[@]} -ge "$jobs" ]; then fuzz_wave "$dir" "${wave[@]}" || failed=1; wave=(); fi
  done
  if [ ${#wave[@]} -gt 0 ]; then fuzz_wave "$dir" "${wave[@]}" || failed=1; fi
  return $failed
}

fuzz_one() {  # fuzz_one <build dir> <harness name>: one harness, output on stdout
  local dir="$1" name="$2" work
  # A copy, so that what the run adds does not land in the repository's seed corpus.
  work="$dir/corpus-run/$name"
  rm -rf "$work" && mkdir -p "$work"
  if [ -d "$here/fuzz/corpus/$name" ]; then cp -r "$here/fuzz/corpus/$name/." "$work/"; fi
  echo "sanitize: fuzz: $name for ${fuzz_seconds} s, seed $fuzz_seed, from $(find "$work" -type f | wc -l) seeds"
  # A crash, leak, timeout (60 s per input: a hang, not a slow certified value, which
  # takes up to ~15 s under ASan) or escaped exception ends the run non-zero, with the
  # input saved under artifacts/.
  "$dir/fuzz/${name}_fuzzer" -seed="$fuzz_seed" -max_total_time="$fuzz_seconds" -timeout=60 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$dir/artifacts/${name}-" "$work"
}

fuzz_wave() {  # fuzz_wave <build dir> <harness name>...: the harnesses side by side
  local dir="$1"; shift
  local name pids=() failed=0 i=0
  for name in "$@"; do
    fuzz_one "$dir" "$name" > "$dir/fuzz-logs/$name.log" 2>&1 &
    pids+=($!)
  done
  for name in "$@"; do
    local rc=0
    wait "${pids[$i]}" || rc=$?
    i=$((i + 1))
    cat "$dir/fuzz-logs/$name.log"
    if [ $rc -ne 0 ]; then
      echo "sanitize: fuzz: $name FAILED (exit $rc); the input is under $dir/artifacts/"
      failed=1
    fi
  done
  return $failed
}

summary=()
status=0
for s in "${stages[@]}"; do
  echo "=== sanitize: $s ==="
  start=$SECONDS
  # In a subshell with errexit on (inside an `if`, bash would ignore set -e in the stage).
  set +e
  (set -e; "stage_$s")
  rc=$?
  set -e
  if [ $rc -eq 0 ]; then result=ok; else result=FAILED; status=1; fi
  summary+=("$s: $result in $((SECONDS - start)) s")
  echo "=== sanitize: $s $result in $((SECONDS - start)) s ==="
done
printf 'sanitize: %s\n' "${summary[@]}"
exit $status
