#!/usr/bin/env bash
# Installs what is missing, builds, and runs the default test suite (all tests but those
# labelled slow) under a virtual X display, since rendering needs one.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install-dependencies.sh"
"$root/scripts/build.sh"
cd "$root/build"
xvfb-run -a -s "-screen 0 1920x1080x24 -noreset" ctest --output-on-failure --label-exclude slow -j2
