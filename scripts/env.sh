# Source this to use the workspace in a shell: the colcon overlay (with the venv as its
# underlay, see scripts/venv_local_setup.sh), localhost-only discovery and coquad's Fast DDS
# profile by default.
#   source scripts/env.sh
_coquad_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# colcon's setup scripts read unset variables; relax nounset while sourcing them
case "$-" in *u*) set +u; source "$_coquad_root/install/setup.bash"; set -u ;;
  *) source "$_coquad_root/install/setup.bash" ;; esac
export ROS_AUTOMATIC_DISCOVERY_RANGE="${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}"
# coquad's Fast DDS profile (announce every 1 s: see the file) unless one is set already
if [ -z "${FASTDDS_DEFAULT_PROFILES_FILE:-}" ] && [ -z "${FASTRTPS_DEFAULT_PROFILES_FILE:-}" ]; then
  export FASTDDS_DEFAULT_PROFILES_FILE="$_coquad_root/install/coquad_bringup/share/coquad_bringup/config/fastdds.xml"
fi
unset _coquad_root
