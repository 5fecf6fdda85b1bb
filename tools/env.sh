# Source this file (bash): puts the bifr workspace in the environment — the virtual
# environment, ROS 2 Jazzy (from /opt/ros/jazzy when present, else from the wheels in the
# venv) and the packages colcon built. tools/setup.sh must have run once.
bifr_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bifr_nounset=$([[ $- == *u* ]] && echo 1 || true)
set +u
if [ -f /opt/ros/jazzy/setup.bash ]; then
  source /opt/ros/jazzy/setup.bash
fi
source "$bifr_root/.venv/bin/activate"
if [ ! -f /opt/ros/jazzy/setup.bash ]; then
  # The wheels install an ament prefix (share/ament_index, cmake configs) into the venv.
  case ":${AMENT_PREFIX_PATH:-}:" in
    *":$VIRTUAL_ENV:"*) ;;
    *) export AMENT_PREFIX_PATH="$VIRTUAL_ENV${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}" ;;
  esac
fi
if [ -f "$bifr_root/install/setup.bash" ]; then
  source "$bifr_root/install/setup.bash"
fi
# `bifr` on PATH (tools/bin holds only it), as a ros2 verb is after sourcing a setup file.
case ":$PATH:" in
  *":$bifr_root/tools/bin:"*) ;;
  *) export PATH="$bifr_root/tools/bin:$PATH" ;;
esac
[ -n "$bifr_nounset" ] && set -u
export ROS_LOG_DIR="${ROS_LOG_DIR:-$bifr_root/build/ros-log}"
unset bifr_nounset
