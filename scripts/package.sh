#!/usr/bin/env bash
# Builds the Debian package rstep_<version>_amd64.deb from a build directory (default build/,
# built by scripts/build.sh) with CPack, and prints its control fields. With --check (as root):
# installs it, runs the installed `rstep --help` and a 2 s walk from /tmp (and through the Python
# module, when packed), and removes it again.
# docs/install.md.
set -euo pipefail
cd "$(dirname "$0")/.."
check=0
build=build
for arg in "$@"; do
  case "$arg" in
    --check) check=1 ;;
    *) build="$arg" ;;
  esac
done
if ! log=$(cd "$build" && cpack -G DEB 2>&1); then
  echo "$log" >&2
  exit 1
fi
deb=$(ls -t "$build"/rstep_*_amd64.deb | head -n 1)
echo "$deb"
dpkg-deb --field "$deb" Package Version Depends Recommends
if [ "$check" = 1 ]; then
  if dpkg -s rstep >/dev/null 2>&1; then
    echo "package.sh --check: a package rstep is installed already; not touching it" >&2
    exit 1
  fi
  dpkg -i "$deb" >/dev/null
  trap 'dpkg -r rstep >/dev/null' EXIT
  out=$(mktemp -d)
  (cd /tmp && rstep --help >/dev/null && rstep walk --plant lipm --duration 2 --out "$out/walk" >/dev/null)
  test -f "$out/walk/summary.json"
  test -f /usr/lib/cmake/rstep/rstepConfig.cmake
  rm -rf "$out"
  echo "installed, walked from /tmp with $(command -v rstep)"
  # The Python module, when the package has it: imported by Debian's interpreter from /tmp,
  # with the installed robot description.
  if dpkg -L rstep | grep -q '/dist-packages/rstep/__init__.py$'; then
    (cd /tmp && /usr/bin/python3 -c 'import rstep
assert rstep.data_file("robots/nao_v5.yaml").startswith("/usr/share/rstep/"), rstep.data_file("robots/nao_v5.yaml")
assert not rstep.walk(duration=2.0)["summary"]["fell"]')
    echo "imported rstep from /tmp with /usr/bin/python3 and walked"
  fi
  echo "removed"
fi
