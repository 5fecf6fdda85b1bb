#!/usr/bin/env bash
# Runs every test of the workspace: sets it up first when needed (tools/setup.sh), then
# pytest over src/*/test and test/, two tests at a time. Extra arguments go to pytest,
# e.g. `tools/test.sh -n 0 -k roundtrip`. Exits non-zero when any test fails or none ran.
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
set +e
python -m pytest -n 2 --dist loadgroup "$@"
status=$?
set -e
if [ "$status" -eq 5 ]; then
  echo "error: no test was collected" >&2
fi
exit "$status"
