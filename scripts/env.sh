# shellcheck shell=bash
# Shared by ./riser and scripts/setup.sh (sourced, never executed).
#
# Defines where things live and how the ROS 2 environment is entered:
#   RISER_ROOT      repository root
#   RISER_VENV      project-local virtual environment   (default: $RISER_ROOT/.venv)
#   RISER_WS        colcon workspace                     ($RISER_ROOT/ros2_ws)
#   RISER_ROS_MODE  "system" (ROS 2 Jazzy from /opt/ros/jazzy) or "wheels" (ROS 2 Jazzy from PyPI)
#
# Environment knobs (all optional):
#   RISER_VENV=/path         use another venv location
#   RISER_PYTHON=/path       interpreter that creates the venv (wheels mode; default: newest python3.1x >= 3.10)
#   RISER_ROS=wheels|system  force the mode (default: system when /opt/ros/jazzy exists or ROS_DISTRO=jazzy
#                            is sourced, wheels otherwise)

RISER_ROOT="${RISER_ROOT:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)}"
RISER_VENV="${RISER_VENV:-$RISER_ROOT/.venv}"
RISER_WS="$RISER_ROOT/ros2_ws"
RISER_JAZZY_SETUP="${RISER_JAZZY_SETUP:-/opt/ros/jazzy/setup.bash}"

riser_log() { printf '[riser] %s\n' "$*" >&2; }
riser_die() { printf '[riser] ERROR: %s\n' "$*" >&2; exit 1; }

# Decide between the system ROS and the PyPI wheels.
riser_detect_mode() {
  if [[ -n "${RISER_ROS:-}" ]]; then
    case "$RISER_ROS" in
      wheels|system) RISER_ROS_MODE="$RISER_ROS" ;;
      *) riser_die "RISER_ROS must be 'wheels' or 'system', not '$RISER_ROS'" ;;
    esac
  elif [[ -n "${ROS_DISTRO:-}" && "${ROS_DISTRO}" != "jazzy" ]]; then
    riser_die "this shell has ROS 2 '$ROS_DISTRO' sourced; the riser monitor targets Jazzy. Open a shell without it (or source $RISER_JAZZY_SETUP), or set RISER_ROS=wheels in a clean shell."
  elif [[ "${ROS_DISTRO:-}" == "jazzy" || -f "$RISER_JAZZY_SETUP" ]]; then
    RISER_ROS_MODE=system
  else
    RISER_ROS_MODE=wheels
  fi
  if [[ "$RISER_ROS_MODE" == system && "${ROS_DISTRO:-}" != "jazzy" && ! -f "$RISER_JAZZY_SETUP" ]]; then
    riser_die "RISER_ROS=system but $RISER_JAZZY_SETUP does not exist and ROS_DISTRO=jazzy is not sourced"
  fi
  export RISER_ROS_MODE
}

# Source a setup script written for interactive shells (they read unset variables).
_riser_source() {
  local had_u=0
  [[ $- == *u* ]] && had_u=1
  set +u
  # shellcheck disable=SC1090
  source "$1"
  local rc=$?
  ((had_u)) && set -u
  return $rc
}

# The environment colcon builds in: the base ROS (system or venv) and the venv, without the workspace.
riser_enter_base_env() {
  riser_detect_mode
  if [[ "$RISER_ROS_MODE" == system && "${ROS_DISTRO:-}" != "jazzy" ]]; then
    _riser_source "$RISER_JAZZY_SETUP"
  fi
  export VIRTUAL_ENV="$RISER_VENV"
  export PATH="$RISER_VENV/bin:$PATH"
  unset PYTHONHOME
  if [[ "$RISER_ROS_MODE" == wheels ]]; then
    # The wheels install an FHS tree (share/<pkg>/cmake, lib/) into the venv root: it is the
    # underlay of the workspace, for CMake (find_package) and the ament index alike.
    export AMENT_PREFIX_PATH="$RISER_VENV${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}"
    export CMAKE_PREFIX_PATH="$RISER_VENV${CMAKE_PREFIX_PATH:+:$CMAKE_PREFIX_PATH}"
  fi
}

# Everything needed to run the suite: base env + the built workspace overlay.
riser_enter_env() {
  riser_enter_base_env
  [[ -f "$RISER_WS/install/setup.bash" ]] || riser_die "workspace not built ($RISER_WS/install/setup.bash missing): run ./riser setup"
  _riser_source "$RISER_WS/install/setup.bash"
}
