#!/usr/bin/env bash
# The large implicit systems of issue 21, each a whole program under /usr/bin/time (wall
# and CPU seconds, so that a loaded machine can still be read), with the machine load:
#   1. heat, nx = 10^4, N = 2^12, pi2-implicit + fft, Newton + KLU (`frode solve`), with
#      frode's own Newton loop (--nonlinear newton, the default) and with KINSOL
#      (--nonlinear kinsol, the reference: the same binary in the same minutes), and with
#      frode's loop keeping every 64th point (--output-every 64: error_max over 66 points;
#      without --out every variant stores only t_0 and t_N, docs/performance.md);
#   2. the 2D reaction-diffusion example D^0.7 u = Laplace(u) - u^3, 100 x 100, L1,
#      h = 0.01, T = 1 (examples/reaction_diffusion.cc, built in-tree as
#      bench/reaction_diffusion_example).
# Builds nothing.
#
# On this project's VMs the time depends on whether the host still backs the memory a
# process touches: right after another process freed it, fresh pages cost ~0.2 ns per
# byte to zero; after ~45 s idle the host has reclaimed them and the kernel's zeroing costs
# ~2 ns per byte (heat touches 820 MB: 0.15 s against 1.6-1.8 s of sys time, the wall
# time 2.2 s against 3.5-4.2 s). PAUSE=S sleeps S seconds before every timed run, so each
# run meets reclaimed memory, as the first run of a session does; the default (0) runs
# back to back, as a benchmark series does. The sys column shows which case a run met.
#
#   [PAUSE=S] bench/large_implicit.sh BUILD_DIR [REPETITIONS]
set -euo pipefail

if [[ $# -lt 1 ]]; then
  echo "usage: $0 BUILD_DIR [REPETITIONS]" >&2
  exit 2
fi
build_dir=$1
repetitions=${2:-1}
pause=${PAUSE:-0}
frode="$build_dir/cli/frode"
rd="$build_dir/bench/reaction_diffusion_example"
for exe in "$frode" "$rd"; do
  if [[ ! -x "$exe" ]]; then
    echo "$0: $exe not found; build it first: cmake --build $build_dir --target frode reaction_diffusion_example" >&2
    exit 2
  fi
done
[[ -x /usr/bin/time ]] || { echo "$0: /usr/bin/time not found (apt-get install time)" >&2; exit 2; }

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# One timed run: prints "wall s | CPU s (user + sys) | sys s".
timed() {
  sleep "$pause"
  /usr/bin/time -f "%e %U %S" -o "$tmp/time" "$@" > "$tmp/out" 2> "$tmp/err" || {
    echo "$0: failed: $*" >&2
    cat "$tmp/err" >&2
    exit 1
  }
  read -r wall user sys < "$tmp/time"
  echo "$wall | $(python3 -c "print(f'{$user + $sys:.2f}')") | $sys"
}

echo "load before: $(uptime)"
echo
echo "pause before each run: ${pause} s"
echo
echo "| case | run | wall s | CPU s | of which sys s |"
echo "|---|---|---|---|---|"
for ((i = 1; i <= repetitions; ++i)); do
  for variant in newton kinsol "newton --output-every 64"; do
    # shellcheck disable=SC2086  # the variant is the solver and optional flags
    echo "| heat nx=1e4, 2^12, pi2-implicit + fft, $variant | $i | $(timed "$frode" solve \
      --problem heat --nx 10000 --alpha 0.5 --scheme pi2-implicit --history fft --h 2^-12 \
      --jacobian sparse --nonlinear $variant --json --quiet) |"
    python3 - "$tmp/out" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
s = d["stats"]
print(f"<!-- heat: status {d['status']}, error at T {d['error_final']:.3g}, "
      f"error_max over the kept points (output_every {d.get('output_every', 1)}) {d['error_max']:.3g}, "
      f"{s['newton_iterations']} Newton iterations, {s['rhs_evals']} f evaluations, "
      f"{s['jacobian_evals']} Jacobians, history {s['seconds_history']:.2f} s -->")
PY
  done
  echo "| reaction-diffusion 100x100, L1, h=0.01 | $i | $(timed "$rd") |"
  echo "<!-- rd: $(head -1 "$tmp/out") -->"
done
echo
echo "load after: $(uptime)"
