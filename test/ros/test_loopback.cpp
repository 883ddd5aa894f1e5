// The scripts' environment keeps ROS on the loopback: scripts/env.sh sets ROS_IP=127.0.0.1 unless the
// user set ROS_IP or ROS_HOSTNAME, and a master started under it (with its C++ rosout node) listens
// on 127.0.0.1, checked with `ss` on the real sockets. roscpp's XML-RPC server (xmlrpcpp) binds all
// interfaces whatever ROS_IP says; that is stated in the README and checked here so a change shows.
#include <unistd.h>

#include <chrono>
#include <sstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "pgmorl/test_support/run_command.h"

using pgmorl::test_support::runCommand;

namespace
{
const std::string kEnv = std::string(PGMORL_REPO) + "/scripts/env.sh";
// a login shell's environment without any ROS variable, then the workspace's own setup
const std::string kBare = "env -i HOME=\"$HOME\" PATH=/usr/bin:/bin:/usr/sbin:/sbin ";
const std::string kSetup = std::string("source ") + PGMORL_DEVEL_SETUP + " ";

// The pid of node `node` on the master at `port`, polled for up to 30 s ("" when it did not come up).
std::string nodePid(const std::string& node, const std::string& port)
{
  const std::string env = "env ROS_MASTER_URI=http://127.0.0.1:" + port + " ROS_IP=127.0.0.1 ";
  for (int i = 0; i < 300; ++i)
  {
    const auto info = runCommand(env + "rosnode info " + node);
    const auto at = info.output.find("Pid: ");
    if (info.status == 0 && at != std::string::npos)
      return info.output.substr(at + 5, info.output.find_first_not_of("0123456789", at + 5) - at - 5);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return "";
}

// Whether process `pid` has listening sockets on the loopback / on every interface (ss -ltnp lines).
void listensOf(const std::string& listen, const std::string& pid, bool& loopback, bool& any)
{
  loopback = any = false;
  std::istringstream lines(listen);
  for (std::string line; std::getline(lines, line);)
  {
    if (line.find("pid=" + pid + ",") == std::string::npos)
      continue;
    loopback = loopback || line.find("127.0.0.1:") != std::string::npos;
    any = any || line.find("0.0.0.0:") != std::string::npos;
  }
}
}  // namespace

TEST(Loopback, EnvShDefaultsToLoopbackAndKeepsAnExplicitChoice)
{
  // the master is not chosen here: launch_checked.sh gives each run its own unless the user named one
  const auto d = runCommand("env -u ROS_IP -u ROS_HOSTNAME -u ROS_MASTER_URI bash -c 'source " + kEnv +
                            "; echo \"$ROS_IP|${ROS_MASTER_URI:-unset}\"'");
  EXPECT_EQ(d.output, "127.0.0.1|unset\n");
  const auto m = runCommand("env ROS_MASTER_URI=http://10.1.2.3:11400 bash -c 'source " + kEnv +
                            "; echo \"$ROS_MASTER_URI\"'");
  EXPECT_EQ(m.output, "http://10.1.2.3:11400\n");
  const auto ip = runCommand("env -u ROS_HOSTNAME ROS_IP=10.1.2.3 bash -c 'source " + kEnv + "; echo \"$ROS_IP\"'");
  EXPECT_EQ(ip.output, "10.1.2.3\n");
  const auto host = runCommand("env -u ROS_IP ROS_HOSTNAME=robot1 bash -c 'source " + kEnv +
                               "; echo \"${ROS_IP:-unset}|$ROS_HOSTNAME\"'");
  EXPECT_EQ(host.output, "unset|robot1\n");
}

TEST(Loopback, MasterAndRosoutListenOnLoopbackOnly)
{
  const int port = 20000 + getpid() % 20000;
  const std::string p = std::to_string(port);
  ASSERT_EQ(runCommand("env -u ROS_IP -u ROS_HOSTNAME -u ROS_MASTER_URI bash -c 'source " + kEnv +
                       "; export ROS_MASTER_URI=http://127.0.0.1:" + p + "; setsid roscore -p " + p +
                       " > /dev/null 2>&1 &'")
                .status,
            0);
  // the new master's rosout (the node list of this master, not of others on the machine)
  const std::string pid = nodePid("/rosout", p);
  const std::string listen = runCommand("ss -ltnpH").output;
  runCommand("pkill -f 'rosmaster --core -p " + p + "'; pkill -f 'roscore -p " + p + "'");
  ASSERT_FALSE(pid.empty()) << "rosout of the test's master did not come up";
  EXPECT_NE(listen.find("127.0.0.1:" + p + " "), std::string::npos) << listen;
  EXPECT_EQ(listen.find("0.0.0.0:" + p + " "), std::string::npos) << listen;
  // rosout's TCPROS server follows ROS_IP; its XML-RPC server (xmlrpcpp) does not
  bool rosout_loopback = false, rosout_any = false;
  listensOf(listen, pid, rosout_loopback, rosout_any);
  EXPECT_TRUE(rosout_any) << "xmlrpcpp now binds the loopback too: update the README's Network section\n" << listen;
  EXPECT_TRUE(rosout_loopback) << listen;
}

// The workspace's own environment (the pgmorl package's catkin env hook) sets ROS_IP=127.0.0.1 when the
// user chose no address, and keeps an explicit choice.
TEST(Loopback, WorkspaceSetupDefaultsToLoopback)
{
  EXPECT_EQ(runCommand(kBare + "bash -c '" + kSetup + "; echo \"${ROS_IP:-unset}\"'").output, "127.0.0.1\n");
  EXPECT_EQ(runCommand(kBare + "ROS_IP=10.1.2.3 bash -c '" + kSetup + "; echo \"$ROS_IP\"'").output, "10.1.2.3\n");
  EXPECT_EQ(runCommand(kBare + "ROS_HOSTNAME=robot1 bash -c '" + kSetup + "; echo \"${ROS_IP:-unset}\"'").output,
            "unset\n");
}

// `source devel/setup.bash` then a bare `roslaunch` (no project script): the master it starts and a
// C++ node's data server listen on the loopback, not on every interface.
TEST(Loopback, BareRoslaunchListensOnLoopback)
{
  const int port = 20000 + (getpid() + 7919) % 20000;
  const std::string p = std::to_string(port);
  ASSERT_EQ(runCommand(kBare + "bash -c '" + kSetup + "; setsid roslaunch -p " + p + " " + PGMORL_REPO +
                       "/test/ros/loopback.launch > /dev/null 2>&1 &'")
                .status,
            0);
  const std::string pid = nodePid("/front_markers", p);
  const std::string listen = runCommand("ss -ltnpH").output;
  runCommand("pkill -INT -f 'roslaunch -p " + p + " '; sleep 2; pkill -KILL -f 'roslaunch -p " + p +
             " '; pkill -f 'rosmaster --core -p " + p + "'");
  ASSERT_FALSE(pid.empty()) << "front_markers under the bare roslaunch did not come up";
  EXPECT_NE(listen.find("127.0.0.1:" + p + " "), std::string::npos) << listen;
  EXPECT_EQ(listen.find("0.0.0.0:" + p + " "), std::string::npos) << listen;
  bool node_loopback = false, node_any = false;
  listensOf(listen, pid, node_loopback, node_any);
  EXPECT_TRUE(node_loopback) << "front_markers' TCPROS server is not on 127.0.0.1\n" << listen;
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
