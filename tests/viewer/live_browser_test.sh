#!/usr/bin/env bash
# CTest entry of the live view's browser test (live_browser_test.py).
#   live_browser_test.sh SOURCE_DIR SWARM WORK_DIR DOMAIN_A DOMAIN_B
# Installs Debian's chromium, chromium-driver and python3-selenium if missing
# (tools/install_deps.sh --viewer), then runs the test with /usr/bin/python3. Exit 77 (CTest:
# skipped) with a loud message if they cannot be installed.
set -uo pipefail
src=$1 swarm=$2 work=$3 domain_a=$4 domain_b=$5
if ! "$src/tools/install_deps.sh" --viewer; then
  echo "################################################################################"
  echo "# SKIPPED live_browser_test: chromium / chromium-driver / python3-selenium are"
  echo "# not installed and could not be installed (tools/install_deps.sh --viewer)."
  echo "################################################################################"
  exit 77
fi
rm -rf "$work"
mkdir -p "$work"
exec /usr/bin/python3 "$src/tests/viewer/live_browser_test.py" "$swarm" "$work" "$domain_a" "$domain_b"
