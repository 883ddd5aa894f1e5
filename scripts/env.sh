# Sourced by the other scripts: Debian's python first (pyenv's python3 lacks catkin_pkg/rospy,
# ros_stack.md P1), workspace location, ROS_HOME inside the workspace.
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
PGMORL_REPO=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
export PGMORL_REPO
export PGMORL_WS=${PGMORL_WS:-$PGMORL_REPO/.ws}
export ROS_HOME=${ROS_HOME:-$PGMORL_WS/ros_home}
