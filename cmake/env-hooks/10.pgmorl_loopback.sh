# Sourced by the workspace's setup.sh/setup.bash (a catkin environment hook of the pgmorl package).
# ROS 1 has no authentication: unless the user chose an address (ROS_IP or ROS_HOSTNAME), the master
# and the nodes' data connections of a bare `roslaunch` listen on the loopback only, as they do under
# the project's scripts (scripts/env.sh). Running across hosts means setting ROS_IP (or ROS_HOSTNAME)
# and ROS_MASTER_URI explicitly (README, "Network").
if [ -z "${ROS_IP:-}" ] && [ -z "${ROS_HOSTNAME:-}" ]; then
  export ROS_IP=127.0.0.1
fi
