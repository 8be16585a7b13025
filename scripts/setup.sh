#!/usr/bin/env bash
# Set-up of the riser monitor from nothing: ./riser setup (./riser run and ./riser test call it).
#
#   1. prerequisites   python3 >= 3.10 with venv + headers, cmake >= 3.16, C and C++ compilers, ninja or make
#   2. venv            project-local .venv (wheels mode), or .venv --system-site-packages over /opt/ros/jazzy
#   3. pip             requirements.txt (every ros-* pinned to Jazzy); skipped while its hash is unchanged
#   4. CMake fix-ups   rewrite the wheel builder's absolute include paths (scripts/fix_cmake_paths.py)
#   5. colcon build    ros2_ws (riser_msgs + riser_monitor, --symlink-install); skipped while none of its
#                      build inputs changed (riser_msgs/*, riser_monitor/{setup.py,setup.cfg,package.xml,
#                      resource,config,launch,security}); Python sources need no rebuild (symlink install)
#
# Idempotent: a second run with nothing changed checks two stamps and returns in well under a second.
# Options: --force (redo pip and colcon), --check (prerequisites only).  Knobs: see scripts/env.sh.
set -Eeuo pipefail

# shellcheck source=scripts/env.sh
source "$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/env.sh"

STEP="start"
# Ctrl-C: say so and stop (exit 130), before a killed check can be read as a broken environment
trap 'trap - ERR; printf "[riser setup] interrupted in step: %s\n" "$STEP" >&2; exit 130' INT TERM
trap 'rc=$?; printf "[riser setup] FAILED in step: %s (exit code %s)\n" "$STEP" "$rc" >&2; exit $rc' ERR
step() { STEP="$*"; printf '[riser setup] %s\n' "$*" >&2; }
fail() { printf '[riser setup] FAILED in step: %s\n%s\n' "$STEP" "$*" >&2; exit 1; }

FORCE=0
CHECK_ONLY=0
for arg in "$@"; do
  case "$arg" in
    --force) FORCE=1 ;;
    --check) CHECK_ONLY=1 ;;
    -h|--help) awk 'NR > 1 && !/^#/ { exit } NR > 1 { sub(/^# ?/, ""); print }' "${BASH_SOURCE[0]}"; exit 0 ;;
    *) fail "unknown option '$arg' (known: --force, --check)" ;;
  esac
done

t_start=$(date +%s.%N)
elapsed() { awk -v a="$t_start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }'; }

# One set-up at a time per checkout (concurrent ./riser test runs share the venv and workspace).
if command -v flock >/dev/null 2>&1; then
  lock_file="${TMPDIR:-/tmp}/riser-setup-$(printf '%s' "$RISER_ROOT" | sha256sum | cut -c1-16).lock"
  exec 9>"$lock_file"
  flock 9
fi

# ---------------------------------------------------------------------------------------------
STEP="choose ROS source"
riser_detect_mode

# ---------------------------------------------------------------------------------------------
STEP="check prerequisites"
missing=()

version_ge() {  # version_ge 3.25.1 3.16  -> true when $1 >= $2
  [[ "$(printf '%s\n%s\n' "$2" "$1" | sort -V | head -n1)" == "$2" ]]
}

python_ok() {  # python_ok EXE -> prints "X.Y" when EXE is CPython 3.10..3.13
  "$1" -c 'import sys; v = sys.version_info; ok = (3, 10) <= v[:2] <= (3, 13); print(f"{v[0]}.{v[1]}") if ok else sys.exit(1)' 2>/dev/null
}

if [[ -x "$RISER_VENV/bin/python" ]]; then
  PY="$RISER_VENV/bin/python"   # an existing venv decides the interpreter
  python_ok "$PY" >/dev/null || fail "$RISER_VENV exists but its python does not run or is not 3.10-3.13; move it away (or set RISER_VENV=/other/path) and run again"
elif [[ "$RISER_ROS_MODE" == system ]]; then
  PY="${RISER_PYTHON:-$(command -v /usr/bin/python3 || command -v python3 || true)}"
else
  PY="${RISER_PYTHON:-}"
  if [[ -z "$PY" ]]; then
    for cand in python3 python3.12 python3.11 python3.13 python3.10; do
      if command -v "$cand" >/dev/null 2>&1 && python_ok "$cand" >/dev/null; then PY="$(command -v "$cand")"; break; fi
    done
  fi
fi
if [[ -z "${PY:-}" ]] || ! PYVER="$(python_ok "$PY")"; then
  if [[ -z "${PY:-}" ]]; then found="none on PATH"
  elif ! command -v "$PY" >/dev/null 2>&1; then found="$PY does not exist"
  else found="$PY is $("$PY" -V 2>&1 | head -n1)"; fi
  missing+=("python3 3.10-3.13 ($found; Debian/Ubuntu: apt install python3 python3-venv python3-dev; or set RISER_PYTHON=/path/to/python3.X)")
else
  if [[ ! -x "$RISER_VENV/bin/python" ]] && ! "$PY" -c 'import venv, ensurepip' 2>/dev/null; then
    missing+=("the venv module of $PY with ensurepip (Debian/Ubuntu: apt install python${PYVER}-venv)")
  fi
  if ! "$PY" -c 'import os, sys, sysconfig; sys.exit(0 if os.path.exists(os.path.join(sysconfig.get_paths()["include"], "Python.h")) else 1)' 2>/dev/null; then
    missing+=("Python $PYVER headers (Python.h) to compile riser_msgs' Python bindings (Debian/Ubuntu: apt install python${PYVER}-dev)")
  fi
fi
if ! command -v cmake >/dev/null 2>&1; then
  missing+=("cmake >= 3.16 (Debian/Ubuntu: apt install cmake)")
else
  cmake_ver="$(cmake --version | head -n1 | awk '{print $3}')"
  version_ge "$cmake_ver" 3.16 || missing+=("cmake >= 3.16 (found $cmake_ver)")
fi
CC_FOUND="${CC:-$(command -v cc || command -v gcc || command -v clang || true)}"
CXX_FOUND="${CXX:-$(command -v c++ || command -v g++ || command -v clang++ || true)}"
[[ -n "$CC_FOUND" ]] || missing+=("a C compiler: cc, gcc or clang (Debian/Ubuntu: apt install build-essential)")
[[ -n "$CXX_FOUND" ]] || missing+=("a C++ compiler: c++, g++ or clang++ (Debian/Ubuntu: apt install build-essential)")
if command -v ninja >/dev/null 2>&1; then
  GENERATOR=(-G Ninja)
elif command -v make >/dev/null 2>&1; then
  GENERATOR=()
else
  missing+=("a build tool: ninja or make (Debian/Ubuntu: apt install ninja-build)")
fi
if [[ "$RISER_ROS_MODE" == wheels && "$(uname -s)" != Linux ]]; then
  missing+=("Linux: the ROS 2 Jazzy wheels on PyPI are manylinux builds (on other systems install ROS 2 Jazzy natively and use the ROS-host path of the README)")
fi
if ((${#missing[@]})); then
  {
    printf '[riser setup] missing prerequisites:\n'
    printf '  - %s\n' "${missing[@]}"
  } >&2
  exit 1
fi
if ((CHECK_ONLY)); then
  printf '[riser setup] prerequisites OK: %s (Python %s), cmake %s, %s, %s, %s; ROS from %s\n' \
    "$PY" "$PYVER" "$cmake_ver" "$CC_FOUND" "$CXX_FOUND" "${GENERATOR[*]:-make}" "$RISER_ROS_MODE" >&2
  exit 0
fi

# ---------------------------------------------------------------------------------------------
STEP="create the virtual environment $RISER_VENV"
mode_file="$RISER_VENV/.riser-ros-mode"
if [[ ! -x "$RISER_VENV/bin/python" ]]; then
  step "creating $RISER_VENV with $PY (Python $PYVER, ROS from $RISER_ROS_MODE)"
  venv_args=()
  [[ "$RISER_ROS_MODE" == system ]] && venv_args+=(--system-site-packages)
  if ! "$PY" -m venv "${venv_args[@]}" "$RISER_VENV" || ! "$RISER_VENV/bin/python" -m pip --version >/dev/null 2>&1; then
    rm -rf "$RISER_VENV"   # made just now by this step: leave nothing half-made behind
    fail "could not create a working venv with $PY -m venv (Debian/Ubuntu: apt install python${PYVER}-venv)"
  fi
  printf '%s\n' "$RISER_ROS_MODE" >"$mode_file"
elif [[ -f "$mode_file" && "$(cat "$mode_file")" != "$RISER_ROS_MODE" ]]; then
  fail "$RISER_VENV was made for ROS from '$(cat "$mode_file")' but this shell selects '$RISER_ROS_MODE'; set RISER_ROS=$(cat "$mode_file"), or use another venv: RISER_VENV=$RISER_ROOT/.venv-$RISER_ROS_MODE ./riser setup"
elif [[ ! -f "$mode_file" ]]; then
  printf '%s\n' "$RISER_ROS_MODE" >"$mode_file"
fi
VPY="$RISER_VENV/bin/python"

# ---------------------------------------------------------------------------------------------
STEP="install Python requirements (pip install -r requirements.txt)"
req="$RISER_ROOT/requirements.txt"
req_stamp="$RISER_VENV/.riser-requirements.sha256"
req_hash="$( { cat "$req"; echo "mode=$RISER_ROS_MODE python=$PYVER filter=2"; } | sha256sum | cut -d' ' -f1)"
pip_ran=0
if ((FORCE)) || [[ ! -f "$req_stamp" || "$(cat "$req_stamp")" != "$req_hash" ]]; then
  pip_req="$req"
  pip_extra=()
  if [[ "$RISER_ROS_MODE" == system ]]; then
    # ROS comes from /opt/ros/jazzy, and numpy from apt: ROS's C extensions were compiled against that
    # numpy, so it must not be shadowed.  empy stays pinned to 3.3.4 (colcon-core would otherwise
    # pull EmPy 4 into the venv, ahead of apt's empy 3, and rosidl's templates need empy 3).
    riser_enter_base_env   # source /opt/ros/jazzy so pip sees what ROS already provides
    pip_req="$RISER_VENV/.riser-requirements-system.txt"
    sys_numpy="$("$VPY" -c 'import numpy; print(numpy.__version__)' 2>/dev/null || true)"
    if [[ -n "$sys_numpy" ]]; then
      grep -Ev '^(ros-|numpy==)' "$req" >"$pip_req"
      printf 'numpy==%s\n' "$sys_numpy" >"$RISER_VENV/.riser-constraints-system.txt"
      pip_extra+=(-c "$RISER_VENV/.riser-constraints-system.txt")
    else
      grep -Ev '^ros-' "$req" >"$pip_req"
    fi
  fi
  step "pip install -r ${pip_req#"$RISER_ROOT"/} into ${RISER_VENV#"$RISER_ROOT"/} (first time: ~500 MB, about a minute)"
  set +e
  # Drop pip's notes about configured local index/find-links folders that hold no such project
  # (sed, not grep -v: grep exits 1 when every line is dropped, which pipefail would make fatal).
  PIP_DISABLE_PIP_VERSION_CHECK=1 "$VPY" -m pip install --progress-bar off -r "$pip_req" "${pip_extra[@]}" 2>&1 \
    | sed -E "/^(WARNING: Location '.*' is ignored: it is neither a file nor a directory\.|WARNING: Url '.*' is ignored|Requirement already satisfied: )/d" >&2
  pip_rc=${PIPESTATUS[0]}
  set -e
  ((pip_rc == 0)) || fail "pip install failed (exit code $pip_rc); see the messages above"
  printf '%s\n' "$req_hash" >"$req_stamp"
  pip_ran=1
fi

# ---------------------------------------------------------------------------------------------
STEP="colcon build of $RISER_WS"
build_stamp="$RISER_WS/install/.riser-build.sha256"
build_inputs() {  # everything a rebuild depends on; Python sources are symlink-installed and excluded
  cd "$RISER_ROOT"
  echo "mode=$RISER_ROS_MODE python=$(readlink -f "$VPY") req=$req_hash"
  for link in "$RISER_WS"/src/*; do echo "src: ${link##*/} -> $(readlink "$link" || echo "$link")"; done
  find riser_msgs riser_monitor/setup.py riser_monitor/setup.cfg riser_monitor/package.xml \
       riser_monitor/resource riser_monitor/config riser_monitor/launch riser_monitor/security riser_monitor/foxglove \
       -type f ! -path '*/__pycache__/*' ! -name '*.pyc' 2>/dev/null | LC_ALL=C sort | xargs -r sha256sum
}
build_hash="$(build_inputs | sha256sum | cut -d' ' -f1)"
built_ok() {
  [[ -f "$RISER_WS/install/setup.bash" && -f "$RISER_WS/install/riser_msgs/share/riser_msgs/package.xml" \
     && -x "$RISER_WS/install/riser_monitor/lib/riser_monitor/monitor" && -f "$build_stamp" \
     && "$(cat "$build_stamp")" == "$build_hash" ]]
}
if ((FORCE || pip_ran)) || ! built_ok; then
  riser_enter_base_env
  if [[ "$RISER_ROS_MODE" == wheels ]]; then
    STEP="fix the absolute paths in the ROS wheels' CMake files (scripts/fix_cmake_paths.py)"
    "$VPY" "$RISER_ROOT/scripts/fix_cmake_paths.py" "$RISER_VENV" >&2
  fi
  STEP="colcon build of $RISER_WS"
  # colcon runs on the venv's interpreter in both modes (also when it comes from apt on a ROS host):
  # ament_python writes sys.executable into the installed executables' shebang, and they must see
  # the venv's packages.
  "$VPY" -c 'import colcon_core' 2>/dev/null || fail "colcon is not importable by $VPY (requirements.txt lists colcon-common-extensions)"
  step "colcon build --symlink-install in ${RISER_WS#"$RISER_ROOT"/} (riser_msgs, riser_monitor; ~20 s)"
  rm -f "$build_stamp"
  set +e
  (
    cd "$RISER_WS"
    "$VPY" -c 'import sys; from colcon_core.command import main; sys.argv[0] = "colcon"; sys.exit(main())' \
      build --symlink-install --base-paths src \
      --cmake-args -DPython3_EXECUTABLE="$VPY" -DBUILD_TESTING=OFF "${GENERATOR[@]}" 2>&1
  ) | sed -E "/WARNING:colcon\.colcon_ros\.prefix_path\.ament:The path '[^']*' in the environment variable AMENT_PREFIX_PATH doesn't contain any 'local_setup\.\*' files\./d" >&2
  colcon_rc=${PIPESTATUS[0]}
  set -e
  ((colcon_rc == 0)) || fail "colcon build failed (exit code $colcon_rc); details above and in ${RISER_WS#"$RISER_ROOT"/}/log/latest_build"
  [[ -x "$RISER_WS/install/riser_monitor/lib/riser_monitor/monitor" ]] \
    || fail "colcon finished but install/riser_monitor/lib/riser_monitor/monitor is missing (check setup.cfg [install] install_scripts)"
  printf '%s\n' "$build_hash" >"$build_stamp"
  step "done in $(elapsed) s"
else
  printf '[riser setup] up to date (%s s): %s, ROS 2 Jazzy from %s, workspace built\n' \
    "$(elapsed)" "${RISER_VENV#"$RISER_ROOT"/}" "$RISER_ROS_MODE" >&2
fi
