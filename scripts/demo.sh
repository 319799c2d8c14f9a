#!/usr/bin/env bash
# Installs what is missing, builds, and runs the demo on built-in data into ./demo-output.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install-dependencies.sh"
"$root/scripts/build.sh"
cd "$root"
xvfb-run -a -s "-screen 0 1920x1080x24 -noreset" "$root/build/bin/tubular" demo "$root/demo-output"
