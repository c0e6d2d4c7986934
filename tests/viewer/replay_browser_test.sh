#!/usr/bin/env bash
# CTest entry of the replay page's browser test (replay_browser_test.py).
#   replay_browser_test.sh SOURCE_DIR SWARM WORK_DIR
# Installs Debian's chromium, chromium-driver and python3-selenium if missing
# (tools/install_deps.sh --viewer; needs root or sudo), then runs the test with Debian's
# /usr/bin/python3. Exit 77 (CTest: skipped) with a loud message if they cannot be installed.
set -uo pipefail
src=$1 swarm=$2 work=$3
if ! "$src/tools/install_deps.sh" --viewer; then
  echo "################################################################################"
  echo "# SKIPPED replay_browser_test: chromium / chromium-driver / python3-selenium are"
  echo "# not installed and could not be installed (tools/install_deps.sh --viewer)."
  echo "################################################################################"
  exit 77
fi
rm -rf "$work"
mkdir -p "$work"
exec /usr/bin/python3 "$src/tests/viewer/replay_browser_test.py" "$swarm" "$work" "$work/replay.png"
