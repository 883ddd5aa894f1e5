// rostest client of evolution_resume.test: checkpoint + resume of a real run survive a SIGKILL.
// (1) The learners give the same result for the same goal whichever learner runs it (the seeds
// come from the goal). (2) An uninterrupted run and a run killed (SIGKILL) right after generation
// 1's checkpoint and resumed end with bit-identical archives, manifests and policy files.
// (3) A corrupt checkpoint, one of another seed and a missing one are refused with exit 1 and a
// message naming the problem, and the folder is left byte-for-byte as it was.
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <actionlib/client/simple_action_client.h>
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <pgmorl/policy_state.h>
#include <pgmorl/ros/conversions.h>
#include <pgmorl_evolution/checkpoint.h>
#include <pgmorl_learner/config_msg.h>
#include <pgmorl_msgs/TaskAction.h>

namespace
{
std::string readFile(const std::string& p)
{
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

bool exists(const std::string& p)
{
  struct stat st;
  return stat(p.c_str(), &st) == 0;
}

// Starts evolution_node as /<name>, output into log_path; returns its pid.
pid_t spawnNode(const std::string& name, const std::string& log_path)
{
  const pid_t pid = fork();
  if (pid == 0)
  {
    FILE* f = std::fopen(log_path.c_str(), "w");
    if (f)
    {
      dup2(fileno(f), 1);
      dup2(fileno(f), 2);
    }
    const std::string n = "__name:=" + name;
    execl(EVOLUTION_NODE_BIN, EVOLUTION_NODE_BIN, n.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

int waitExit(pid_t pid)
{
  int st = 0;
  waitpid(pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

// Runs the node to its end; returns exit status and output.
std::pair<int, std::string> runNode(const std::string& name, const std::string& log_path)
{
  const int rc = waitExit(spawnNode(name, log_path));
  return { rc, readFile(log_path) };
}

std::string runDir()
{
  std::string d;
  ros::param::get("~run_dir", d);
  return d;
}

// Every file of the run folder that the result consists of.
std::map<std::string, std::string> resultFiles(const std::string& dir)
{
  std::map<std::string, std::string> out;
  const std::string manifest = readFile(dir + "/policies/manifest.csv");
  out["manifest.csv"] = manifest;
  std::stringstream ss(manifest);
  std::string line;
  std::getline(ss, line);
  while (std::getline(ss, line))
  {
    const std::string file = line.substr(line.rfind(',') + 1);
    out[file] = readFile(dir + "/policies/" + file);
  }
  return out;
}
}  // namespace

TEST(EvolutionResume, LearnersGiveTheSameResultForTheSameGoal)
{
  using Client = actionlib::SimpleActionClient<pgmorl_msgs::TaskAction>;
  Client a("/learner_0/task", true), b("/learner_1/task", true);
  ASSERT_TRUE(a.waitForServer(ros::Duration(60.0)));
  ASSERT_TRUE(b.waitForServer(ros::Duration(60.0)));
  pgmorl_msgs::TaskGoal g;
  g.task_id = 7;
  pgmorl::toMsg(pgmorl::PolicyState::fresh(pgmorl::NetShape{ 8, 2, 2, 64 }, 99), g.policy);
  g.weight = { 0.3, 0.7 };
  g.iterations = 2;
  g.global_iteration_offset = 1;
  g.total_iterations = 6;
  g.seed = 3;
  g.snapshot_iterations = { 1, 2 };
  g.config = pgmorl_learner::toMsg(pgmorl_learner::MopgConfig());
  g.config.steps_per_env = 128;
  g.config.num_envs = 2;
  a.sendGoal(g);
  b.sendGoal(g);
  ASSERT_TRUE(a.waitForResult(ros::Duration(120.0)));
  ASSERT_TRUE(b.waitForResult(ros::Duration(120.0)));
  const auto ra = a.getResult(), rb = b.getResult();
  ASSERT_TRUE(ra->success) << ra->message;
  ASSERT_TRUE(rb->success) << rb->message;
  ASSERT_EQ(ra->snapshots.size(), 2u);
  ASSERT_EQ(rb->snapshots.size(), 2u);
  for (int i = 0; i < 2; ++i)
  {
    EXPECT_EQ(ra->snapshots[i].objectives, rb->snapshots[i].objectives);
    EXPECT_TRUE(pgmorl::fromMsg(ra->snapshots[i].policy) == pgmorl::fromMsg(rb->snapshots[i].policy));
  }
  EXPECT_EQ(ra->env_steps, rb->env_steps);
}

TEST(EvolutionResume, KilledAndResumedRunEqualsUninterruptedRun)
{
  const std::string dir = runDir();
  ASSERT_FALSE(dir.empty());
  ASSERT_EQ(system(("mkdir -p " + dir).c_str()), 0);

  const auto t0 = std::chrono::steady_clock::now();
  const auto ref = runNode("evo_ref", dir + "/ref.log");
  ASSERT_EQ(ref.first, 0) << ref.second;
  const double ref_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // killed right after generation 1's checkpoint (warm-up = stage 0, generation 1 = stage 1)
  const std::string ck = dir + "/kill/checkpoint.bin";
  const pid_t pid = spawnNode("evo_kill", dir + "/kill1.log");
  bool killed = false;
  std::size_t stages_at_kill = 0;
  bool tasks_left = false;
  for (int i = 0; i < 12000 && !killed; ++i)  // up to 240 s
  {
    if (exists(ck))
    {
      try
      {
        const auto c = pgmorl_evolution::loadCheckpoint(ck);
        if (c.stages.size() >= 2)
        {
          kill(pid, SIGKILL);
          killed = true;
          stages_at_kill = c.stages.size();
          tasks_left = !c.next_tasks.empty();
        }
      }
      catch (const std::exception& e)
      {
        ADD_FAILURE() << "checkpoint unreadable while the run writes it: " << e.what();
      }
    }
    if (!killed)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const int st1 = waitExit(pid);
  ASSERT_TRUE(killed) << readFile(dir + "/kill1.log");
  EXPECT_EQ(st1, -1) << "the node was not killed by the signal";
  EXPECT_EQ(stages_at_kill, 2u);
  ASSERT_TRUE(tasks_left) << "killed after the last stage: nothing left to resume";
  EXPECT_FALSE(exists(dir + "/kill/policies/manifest.csv")) << "the killed run had already finished";

  ros::param::set("/evo_kill/resume", true);
  const auto res = runNode("evo_kill", dir + "/kill2.log");
  ASSERT_EQ(res.first, 0) << res.second;
  EXPECT_NE(res.second.find("resumed from"), std::string::npos) << res.second;

  const auto a = pgmorl_evolution::loadCheckpoint(dir + "/ref/checkpoint.bin");
  const auto b = pgmorl_evolution::loadCheckpoint(ck);
  EXPECT_TRUE(a.next_tasks.empty());
  EXPECT_EQ(a.stages.size(), 3u);
  EXPECT_EQ(b.stages.size(), 3u);
  ASSERT_EQ(a.archive.size(), b.archive.size());
  ASSERT_GT(a.archive.size(), 0u);
  for (std::size_t i = 0; i < a.archive.size(); ++i)
  {
    EXPECT_EQ(a.archive[i].first, b.archive[i].first);
    EXPECT_EQ(a.archive[i].second, b.archive[i].second);  // bit-identical objectives
  }
  EXPECT_EQ(a.env_steps, b.env_steps);
  EXPECT_EQ(a.graph_size, b.graph_size);
  const auto fa = resultFiles(dir + "/ref"), fb = resultFiles(dir + "/kill");
  EXPECT_EQ(fa.size(), a.archive.size() + 1);
  EXPECT_TRUE(fa == fb) << "manifest or policy files differ";
  std::printf("[ resume ] uninterrupted run %.1f s; archive %zu points; killed after stage %zu and resumed: "
              "identical\n",
              ref_s, a.archive.size(), stages_at_kill - 1);
}

// Copies the finished ref run into <dir>/<name>, runs the node there with resume and expects a
// refusal naming `must` with the folder unchanged.
void expectResumeRefused(const std::string& name, const std::string& must, void (*spoil)(const std::string&),
                         int seed)
{
  const std::string dir = runDir() + "/" + name;
  ASSERT_EQ(system(("rm -rf " + dir + " && cp -r " + runDir() + "/ref " + dir).c_str()), 0);
  if (spoil)
    spoil(dir);
  const std::string listing_cmd = "cd " + dir + " && find . -type f -exec md5sum {} + | sort";
  auto listing = [&]() {
    std::string out;
    FILE* p = popen(listing_cmd.c_str(), "r");
    char buf[512];
    while (p && fgets(buf, sizeof buf, p))
      out += buf;
    if (p)
      pclose(p);
    return out;
  };
  const std::string before = listing();
  ros::param::set("/evo_kill/output_dir", dir);
  ros::param::set("/evo_kill/resume", true);
  ros::param::set("/evo_kill/seed", seed);
  const auto r = runNode("evo_kill", runDir() + "/" + name + ".log");
  ros::param::set("/evo_kill/seed", 3);
  EXPECT_EQ(r.first, 1) << r.second;
  EXPECT_NE(r.second.find(must), std::string::npos) << "message lacks '" << must << "': " << r.second;
  EXPECT_EQ(listing(), before) << "the refused resume changed the folder";
}

TEST(EvolutionResume, CorruptCheckpointIsRefused)
{
  expectResumeRefused("corrupt", "checksum mismatch",
                      [](const std::string& d) {
                        std::fstream f(d + "/checkpoint.bin", std::ios::in | std::ios::out | std::ios::binary);
                        f.seekp(200);
                        f.put('\x7f');
                      },
                      3);
}

TEST(EvolutionResume, CheckpointOfAnotherSeedIsRefused)
{
  expectResumeRefused("other_seed", "seed: checkpoint 3, this run 4", nullptr, 4);
}

TEST(EvolutionResume, MissingCheckpointIsRefused)
{
  expectResumeRefused("missing", "no checkpoint",
                      [](const std::string& d) { std::remove((d + "/checkpoint.bin").c_str()); }, 3);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_evolution_resume");
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(1);
  spinner.start();
  return RUN_ALL_TESTS();
}
