# Sourced by the other scripts: Debian's python first (a pyenv python3 earlier in PATH lacks
# catkin_pkg/rospy, and catkin_make would pick it), workspace location, ROS_HOME inside the workspace.
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
PGMORL_REPO=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
export PGMORL_REPO
export PGMORL_WS=${PGMORL_WS:-$PGMORL_REPO/.ws}
export ROS_HOME=${ROS_HOME:-$PGMORL_WS/ros_home}
# Loopback unless the user chooses otherwise: ROS 1 has no authentication, so by default the master
# and the nodes' data connections listen on 127.0.0.1 only. Running across hosts means setting
# ROS_IP (or ROS_HOSTNAME) and ROS_MASTER_URI explicitly (README, "Network").
if [[ -z "${ROS_IP:-}" && -z "${ROS_HOSTNAME:-}" ]]; then
  export ROS_IP=127.0.0.1
fi
# ROS_MASTER_URI is left as the user set it: launch_checked.sh gives each run a master of its own on a
# free port unless the user named one.
