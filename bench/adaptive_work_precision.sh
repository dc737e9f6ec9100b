#!/usr/bin/env bash
# Work-precision diagrams of issue 19 (docs/performance.md, "Adaptive step size and
# non-uniform meshes"): for each problem of bench/adaptive_bench.cc, the error at T and the
# largest error against the steps and against the CPU seconds, for the uniform mesh, the
# graded meshes r = 1.5, 2, 3 and the adaptive mesh (pi2-implicit throughout). Builds nothing.
#
#   bench/adaptive_work_precision.sh BUILD_DIR [OUT_DIR] [CSV]
#
# Runs `adaptive_bench` (its uniform, graded and adaptive rows; not the cost/ and l1/
# families) into CSV (default OUT_DIR/adaptive_work_precision.csv) unless CSV already
# exists, then writes OUT_DIR/work-precision-<problem>.png. CPU time is the seconds axis:
# the solves are single-threaded, so it is what an idle core would show.
set -euo pipefail

if [[ $# -lt 1 ]]; then
  echo "usage: $0 BUILD_DIR [OUT_DIR] [CSV]" >&2
  exit 2
fi
build_dir=$1
top=$(cd "$(dirname "$0")/.." && pwd)
out_dir=${2:-$top/docs/img}
csv=${3:-$out_dir/adaptive_work_precision.csv}
bench="$build_dir/bench/adaptive_bench"
command -v gnuplot >/dev/null || { echo "$0: gnuplot not found (apt-get install gnuplot-nox)" >&2; exit 2; }
mkdir -p "$out_dir"
if [[ ! -s "$csv" ]]; then
  if [[ ! -x "$bench" ]]; then
    echo "$0: $bench not found; build it first: cmake --build $build_dir --target adaptive_bench" >&2
    exit 2
  fi
  # The stiff problem's adaptive solves below tol 1e-8 keep every step of the layer below
  # the soe cutoff exact (30 s of CPU at 1e-9): left out of the diagram.
  { "$bench" --benchmark_format=csv --benchmark_filter='^(relaxation|diethelm)_[^/]*/(uniform/|graded_r|adaptive/)'
    "$bench" --benchmark_format=csv --benchmark_filter='^stiff_1e4/(uniform/|graded_r|adaptive/tol=1e-[3-8]/)'
  } 2> "${csv%.csv}.log" > "$csv"
fi

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
python3 - "$csv" "$tmp" <<'EOF'
import csv, os, sys
path, tmp = sys.argv[1], sys.argv[2]
text = open(path).read().splitlines()
lines = [next(l for l in text if l.startswith("name,"))] + [l for l in text if l.startswith('"')]
scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
series = {}
for row in csv.DictReader(lines):
    if row.get("error_occurred") or not row.get("steps"):
        continue
    problem, mesh = row["name"].split("/")[:2]
    seconds = float(row["cpu_time"]) * scale[row["time_unit"]]
    series.setdefault(problem, {}).setdefault(mesh, []).append(
        (float(row["steps"]), float(row["error_T"]), float(row["error_max"]), seconds))
with open(os.path.join(tmp, "problems"), "w") as problems:
    for problem, meshes in series.items():
        problems.write(problem + " " + " ".join(sorted(meshes)) + "\n")
        for mesh, points in meshes.items():
            with open(os.path.join(tmp, f"{problem}.{mesh}.dat"), "w") as f:
                for p in sorted(points):
                    f.write("%g %g %g %g\n" % p)
EOF

while read -r problem meshes; do
  panel() {  # x column, y column, x label, y label
    local plot=""
    for mesh in $meshes; do
      plot+="\"$tmp/$problem.$mesh.dat\" using $1:$2 with linespoints lw 2 pt 7 title \"${mesh//_/ }\", "
    done
    printf 'set xlabel "%s"\nset ylabel "%s"\nplot %s\n' "$3" "$4" "${plot%, }"
  }
  png="$out_dir/work-precision-$problem.png"
  gnuplot <<EOF
set terminal pngcairo size 1200,900 font ",10"
set output "$png"
set multiplot layout 2,2 title "pi2-implicit on ${problem//_/ }: uniform, graded and adaptive meshes" noenhanced
set logscale xy
set format y "10^{%L}"
set format x "10^{%L}"
set grid
set key bottom left
$(panel 1 2 "steps" "error at T")
$(panel 1 3 "steps" "largest error")
$(panel 4 2 "CPU seconds" "error at T")
$(panel 4 3 "CPU seconds" "largest error")
unset multiplot
EOF
  echo "wrote $png"
done < "$tmp/problems"
