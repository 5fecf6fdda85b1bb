#!/usr/bin/env bash
# The main job: sets the workspace up when needed, then runs the paper's experiment series
# on the virtual bench — fixed and oscillatory tests of Models A and B at the default
# frequency, each recorded to a bag — and prints the results table. Extra arguments go to
# `bifr experiments` (e.g. `tools/main.sh --cycles 60 frequency:=8.0`).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/tools/setup.sh"
source "$root/tools/env.sh"
# The user's ROS_DOMAIN_ID, ROS_AUTOMATIC_DISCOVERY_RANGE and ROS_STATIC_PEERS pass on
# unchanged (a bench over several computers, docs/network.md); only an unset range becomes
# LOCALHOST: no multicast, this computer plus the listed static peers.
export ROS_AUTOMATIC_DISCOVERY_RANGE="${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}"
cd "$root"
exec "$root/tools/bifr" experiments "$@"
