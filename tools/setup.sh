#!/usr/bin/env bash
# Sets up the bifr workspace, idempotently, and writes nothing outside the repository
# (but pip's and colcon's usual caches in the user's home):
#   1. .venv: a virtual environment with the pinned requirements (requirements.txt), or,
#      when /opt/ros/jazzy exists, that ROS with the few extras of
#      requirements-ros-install.in; rebuilt only when the pins or the Python change;
#   2. build/ and install/: `colcon build` of src/, rerun only when a file in src/ changed.
# Usage: tools/setup.sh [--repin]   (--repin: resolve requirements.in anew into requirements.txt)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
venv="$root/.venv"
log() { printf '[setup] %s\n' "$*" >&2; }

python="${BIFR_PYTHON:-python3}"
if ! "$python" -c 'import sys; sys.exit(not ((3, 11) <= sys.version_info[:2] <= (3, 12)))' 2>/dev/null; then
  log "error: $python is $("$python" --version 2>&1 || echo missing); bifr needs Python 3.11 or 3.12"
  log "       (ROS 2 Jazzy wheels exist for cp311 and cp312). Set BIFR_PYTHON to another interpreter."
  exit 2
fi

if [ -f /opt/ros/jazzy/setup.bash ]; then
  mode="ros-install"; requirements="$root/requirements-ros-install.in"; venv_flags=(--system-site-packages)
else
  mode="wheels"; requirements="$root/requirements.txt"; venv_flags=()
fi
if [ "${1:-}" = "--repin" ]; then
  mode="repin"; requirements="$root/requirements.in"
fi

wanted="$mode $(sha256sum "$requirements" | cut -d' ' -f1) $("$python" -c 'import sys; print(sys.version.split()[0])')"
if [ ! -x "$venv/bin/python" ] || [ "$(cat "$venv/.bifr-stamp" 2>/dev/null)" != "$wanted" ]; then
  log "creating $venv ($mode, $("$python" --version))"
  start=$SECONDS
  rm -rf "$venv"
  "$python" -m venv "${venv_flags[@]}" "$venv"
  "$venv/bin/python" -m pip install --quiet --no-input -r "$requirements"
  if [ "$mode" = "repin" ]; then
    { sed -n '1,3p' "$root/requirements.txt"
      "$venv/bin/python" "$root/tools/freeze.py"; } > "$root/requirements.txt.new"
    mv "$root/requirements.txt.new" "$root/requirements.txt"
    wanted="wheels $(sha256sum "$root/requirements.txt" | cut -d' ' -f1) ${wanted##* }"
    log "wrote requirements.txt"
  fi
  echo "$wanted" > "$venv/.bifr-stamp"
  log "venv ready in $((SECONDS - start)) s"
fi

source "$root/tools/env.sh"

# colcon rebuilds when the set of files under src/ or one of their mtimes changed.
sources_stamp="$(cd "$root" && find src -type f -not -name '*.pyc' -printf '%P %T@\n' | sort | sha256sum | cut -d' ' -f1) $mode"
if [ ! -f "$root/install/setup.bash" ] || [ "$(cat "$root/build/.bifr-stamp" 2>/dev/null)" != "$sources_stamp" ]; then
  log "colcon build"
  start=$SECONDS
  (cd "$root" && colcon --log-base build/colcon-log build \
      --base-paths src --build-base build --install-base install --symlink-install \
      --event-handlers console_cohesion- summary+ status- \
      --cmake-args -DBUILD_TESTING=OFF -Wno-dev) >&2
  echo "$sources_stamp" > "$root/build/.bifr-stamp"
  log "built in $((SECONDS - start)) s"
  source "$root/tools/env.sh"
fi
