#!/usr/bin/env bash
# Installs what is missing, builds, and runs the demo on built-in data into ./demo-output.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install-dependencies.sh"
"$root/scripts/build.sh"
cd "$root"
xvfb-run -a -s "-screen 0 1920x1080x24 -noreset" "$root/build/bin/tubular" demo "$root/demo-output"
# The viewer on the same kind of data: the colon workflow and each layout, as pictures.
xvfb-run -a -s "-screen 0 1920x1080x24 -noreset" "$root/build/bin/TubularWorkbench" --testing \
  --python-script "$root/Testing/Workbench/screenshots.py" "$root/demo-output/workbench" \
  --exit-after-script
echo "TubularWorkbench pictures: demo-output/workbench/ (start the viewer with build/bin/TubularWorkbench)"
