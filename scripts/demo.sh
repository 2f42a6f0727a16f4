#!/usr/bin/env bash
# One command on a fresh Debian bookworm machine (as root): installs what is missing, builds,
# and runs `rstep demo`, the paper's experiments on built-in defaults, with a report in
# out/demo/report.md (plots, tables, CSV).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
build/app/rstep demo --out out/demo "$@"
