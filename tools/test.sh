#!/usr/bin/env bash
# Runs every test of the workspace: sets it up first when needed (tools/setup.sh), then
# pytest over src/*/test and test/. Extra arguments go to both pytest runs, e.g.
# `tools/test.sh -k roundtrip`. Exits non-zero when any test fails or none ran.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/tools/setup.sh"
source "$root/tools/env.sh"
# Discovery stays on this machine; logs stay in the build tree; the run gets a domain of its
# own (each test then reserves a fresh one, see conftest.py).
export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
export ROS_LOG_DIR="$root/build/ros-log"
export ROS_DOMAIN_ID="${ROS_DOMAIN_ID:-$(( ($$ % 200) + 1 ))}"
cd "$root"
# Two phases: the tests that run the node graph in real time (marked slow) measure rates and
# timing, so they run one at a time on an otherwise idle machine, after the others have run
# two at a time.
set +e
python -m pytest -n 2 -m "not slow" "$@"
fast=$?
# 2: interrupted by the user (Ctrl-C); do not go on with the slow phase.
if [ "$fast" -eq 2 ]; then exit 2; fi
python -m pytest -m slow "$@"
slow=$?
set -e
status=0
for phase in $fast $slow; do
  # 5: the phase collected no test (e.g. -k selected tests of the other phase only).
  if [ "$phase" -ne 0 ] && [ "$phase" -ne 5 ]; then status=$phase; fi
done
if [ "$fast" -eq 5 ] && [ "$slow" -eq 5 ]; then
  echo "error: no test was collected" >&2
  status=5
fi
exit "$status"
