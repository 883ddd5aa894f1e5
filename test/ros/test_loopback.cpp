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
}

TEST(Loopback, EnvShDefaultsToLoopbackAndKeepsAnExplicitChoice)
{
  const auto d = runCommand("env -u ROS_IP -u ROS_HOSTNAME -u ROS_MASTER_URI bash -c 'source " + kEnv +
                            "; echo \"$ROS_IP|$ROS_MASTER_URI\"'");
  EXPECT_EQ(d.output, "127.0.0.1|http://127.0.0.1:11311\n");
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
  const std::string env = "env ROS_MASTER_URI=http://127.0.0.1:" + p + " ROS_IP=127.0.0.1 ";
  std::string pid;
  for (int i = 0; i < 300 && pid.empty(); ++i)  // up to 30 s for the master and rosout
  {
    const auto info = runCommand(env + "rosnode info /rosout");
    const auto at = info.output.find("Pid: ");
    if (info.status == 0 && at != std::string::npos)
      pid = info.output.substr(at + 5, info.output.find_first_not_of("0123456789", at + 5) - at - 5);
    else
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  const std::string listen = runCommand("ss -ltnpH").output;
  runCommand("pkill -f 'rosmaster --core -p " + p + "'; pkill -f 'roscore -p " + p + "'");
  ASSERT_FALSE(pid.empty()) << "rosout of the test's master did not come up";
  EXPECT_NE(listen.find("127.0.0.1:" + p + " "), std::string::npos) << listen;
  EXPECT_EQ(listen.find("0.0.0.0:" + p + " "), std::string::npos) << listen;
  // rosout's TCPROS server follows ROS_IP; its XML-RPC server (xmlrpcpp) does not
  bool rosout_loopback = false, rosout_any = false;
  std::istringstream lines(listen);
  for (std::string line; std::getline(lines, line);)
  {
    if (line.find("pid=" + pid + ",") == std::string::npos)
      continue;
    rosout_loopback = rosout_loopback || line.find("127.0.0.1:") != std::string::npos;
    rosout_any = rosout_any || line.find("0.0.0.0:") != std::string::npos;
  }
  EXPECT_TRUE(rosout_any) << "xmlrpcpp now binds the loopback too: update the README's Network section\n" << listen;
  EXPECT_TRUE(rosout_loopback) << listen;
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
