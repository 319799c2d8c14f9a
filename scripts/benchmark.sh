#!/usr/bin/env bash
# Builds and runs the benchmarks; each prints its figures and its ratio to a reference run.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/build.sh"
status=0
for benchmark in ConformalBenchmark StretchBenchmark; do
  echo "== $benchmark"
  "$root/build/bin/$benchmark" || status=1
done
exit $status
