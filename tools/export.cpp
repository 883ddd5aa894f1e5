// pgmorl_export: a policy file in a portable form.
//   pgmorl_export POLICY --onnx FILE     the observation normaliser and the actor's mean as an ONNX
//                                        graph in double precision (pgmorl/onnx_export.h)
// Exit status: 0 written, 2 bad arguments, an unreadable policy file or an unwritable FILE.
#include <cstdio>
#include <string>

#include "pgmorl/onnx_export.h"
#include "pgmorl/policy_state.h"

int main(int argc, char** argv) {
  if (argc != 4 || std::string(argv[2]) != "--onnx") {
    std::fprintf(stderr, "usage: pgmorl_export POLICY --onnx FILE\n");
    return 2;
  }
  try {
    const pgmorl::PolicyState p = pgmorl::PolicyState::load(argv[1]);
    pgmorl::writeOnnx(pgmorl::ActorPolicy(p), argv[3]);
    std::printf("pgmorl_export: %s -> %s (observation [batch x %d] -> action_mean [batch x %d], double)\n", argv[1],
                argv[3], p.shape.obs_dim, p.shape.act_dim);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pgmorl_export: %s\n", e.what());
    return 2;
  }
  return 0;
}
