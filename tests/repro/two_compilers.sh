#!/bin/sh
# tests/repro/two_compilers.sh SOURCE_DIR WORK_DIR: acceptance criterion 6 of uq-mav.md 4.11.
# Builds tests/repro/mav_repro_main.cpp and the compute sources it needs with g++ and with
# clang++ (same flags as a Release build, no -ffast-math, no FMA contraction), runs both and
# compares their outputs byte for byte. Exit 77 (skipped) when clang++ is not installed.
set -eu
src="$1"
work="$2"
mkdir -p "$work"
if ! command -v clang++ >/dev/null 2>&1; then
  echo "clang++ not installed (scripts/setup installs clang): skipped"
  exit 77
fi
sources="tests/repro/mav_repro_main.cpp compute/core/input_error.cpp compute/core/atomic_file.cpp compute/core/toml_fields.cpp compute/core/read_file.cpp
  compute/stats/normal.cpp compute/stats/random.cpp
  compute/uq/distribution.cpp compute/uq/design.cpp compute/uq/runner.cpp compute/uq/sobol.cpp"
for f in "$src"/compute/mav/*.cpp; do
  case "$f" in */acceptance.cpp) ;; *) sources="$sources ${f#"$src"/}" ;; esac
done
flags="-std=c++20 -O2 -DNDEBUG -ffp-contract=off -I$src -I/usr/include/eigen3 -pthread"
for cxx in g++ clang++; do
  (cd "$src" && $cxx $flags $sources -o "$work/mav_repro_$cxx" -ltomlplusplus 2>"$work/build_$cxx.log" ||
     $cxx $flags $sources -o "$work/mav_repro_$cxx" 2>>"$work/build_$cxx.log") || {
    echo "build with $cxx failed:"; cat "$work/build_$cxx.log"; exit 1; }
  "$work/mav_repro_$cxx" > "$work/out_$cxx.txt"
done
lines=$(wc -l < "$work/out_g++.txt")
if cmp -s "$work/out_g++.txt" "$work/out_clang++.txt"; then
  echo "g++ and clang++ give the same bytes: $lines runs, $(wc -c < "$work/out_g++.txt") bytes"
  exit 0
fi
echo "g++ and clang++ differ:"
diff "$work/out_g++.txt" "$work/out_clang++.txt" | head -20
exit 1
