# Source this to use the workspace in a shell: venv + colcon overlay + localhost discovery.
#   source scripts/env.sh
_coquad_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# shellcheck disable=SC1091
source "$_coquad_root/.venv/bin/activate"
# colcon's setup scripts read unset variables; relax nounset while sourcing them
case "$-" in *u*) set +u; source "$_coquad_root/install/setup.bash"; set -u ;;
  *) source "$_coquad_root/install/setup.bash" ;; esac
# the wheels' packages (std_msgs, nav_msgs, ...) live in the venv: make ament_index see them
case ":${AMENT_PREFIX_PATH:-}:" in *":$VIRTUAL_ENV:"*) ;;
  *) export AMENT_PREFIX_PATH="${AMENT_PREFIX_PATH:+$AMENT_PREFIX_PATH:}$VIRTUAL_ENV" ;; esac
export ROS_AUTOMATIC_DISCOVERY_RANGE="${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}"
unset _coquad_root
