// bench_checkpoint: size and wall time of saving / loading an evolution checkpoint holding N
// policy states of a given shape (default: MO-Hopper-v3's 11 obs, 3 actions, 3 objectives and an
// archive-sized 1400 states), next to the time of saving the same states as N PolicyState files.
// Usage: bench_checkpoint [num_policies=1400] [obs=11] [act=3] [obj=3] [dir=/tmp]
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <sys/stat.h>

#include "pgmorl_evolution/checkpoint.h"

int main(int argc, char** argv)
{
  const int n = argc > 1 ? std::atoi(argv[1]) : 1400;
  const pgmorl::NetShape shape{ argc > 2 ? std::atoi(argv[2]) : 11, argc > 3 ? std::atoi(argv[3]) : 3,
                                argc > 4 ? std::atoi(argv[4]) : 3, 64 };
  const std::string dir = std::string(argc > 5 ? argv[5] : "/tmp") + "/bench_checkpoint_" + std::to_string(getpid());
  mkdir(dir.c_str(), 0775);
  using Clock = std::chrono::steady_clock;
  auto secs = [](Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); };

  pgmorl_evolution::Checkpoint c;
  c.identity.problem = "bench";
  for (int i = 0; i < n; ++i)
  {
    c.policies.push_back({ i, pgmorl::PolicyState::fresh(shape, static_cast<uint64_t>(i)),
                           std::vector<double>(shape.obj_dim, 1.0 / shape.obj_dim), 1 });
    c.archive.push_back({ i, std::vector<double>(shape.obj_dim, 1.0 * i) });
  }
  const std::string path = dir + "/checkpoint.bin";
  auto t0 = Clock::now();
  pgmorl_evolution::saveCheckpoint(c, path);
  const double save_s = secs(t0);
  struct stat st;
  stat(path.c_str(), &st);
  t0 = Clock::now();
  const auto back = pgmorl_evolution::loadCheckpoint(path);
  const double load_s = secs(t0);
  t0 = Clock::now();
  for (const auto& p : c.policies)
    p.state.save(dir + "/" + std::to_string(p.id) + ".policy");
  const double files_s = secs(t0);
  bool same = back.policies.size() == c.policies.size();
  for (std::size_t i = 0; same && i < c.policies.size(); ++i)
    same = back.policies[i].state == c.policies[i].state;
  std::printf("policies %d (shape %d/%d/%d/%d): checkpoint %.1f MB, save (incl. fsync) %.3f s, load+verify %.3f s; "
              "same states as %d PolicyState files saved in %.3f s (ratio save/files %.2f); round trip %s\n",
              n, shape.obs_dim, shape.act_dim, shape.obj_dim, shape.hidden, st.st_size / 1e6, save_s, load_s, n,
              files_s, save_s / files_s, same ? "identical" : "DIFFERENT");
  std::system(("rm -rf " + dir).c_str());
  return same ? 0 : 1;
}
