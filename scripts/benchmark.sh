#!/usr/bin/env bash
# Builds and runs the benchmarks; each prints its figures and its ratio to a reference run.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/build.sh"
status=0
mkdir -p "$root/benchmark-output"
cd "$root/benchmark-output"
for benchmark in CommandBenchmark ConformalBenchmark StretchBenchmark DissectionBenchmark SegmentationBenchmark RepairBenchmark PolypBenchmark RegistrationBenchmark SSMBenchmark PlatesBenchmark GroupTestsBenchmark WorkbenchBenchmark; do
  echo "== $benchmark"
  # The dissection benchmark renders: give it a virtual display.
  xvfb-run -a -s "-screen 0 1920x1080x24 -noreset" "$root/build/bin/$benchmark" || status=1
done
echo "== SegmentationBenchmark 512 700 (the longest real scans)"
"$root/build/bin/SegmentationBenchmark" 512 700 || status=1
exit $status
