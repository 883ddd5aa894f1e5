// pgmorl_hv: hypervolume and sparsity of a front read from a file or stdin.
// Usage: pgmorl_hv [--ref r1,r2,...] [FILE|-]   (see --help). Exit 0 ok, 2 on bad usage/input.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>

#include "pgmorl/front_io.h"
#include "pgmorl/hypervolume.h"
#include "pgmorl/pareto.h"

namespace {

const char* kHelp =
    "Usage: pgmorl_hv [--ref r1,r2,...] [FILE|-]\n"
    "Reads a front: one objective vector per line (objectives are maximised), numbers separated\n"
    "by commas or whitespace; '#' starts a comment; blank lines are ignored. FILE '-' or none\n"
    "reads stdin. Prints:\n"
    "  N              number of points read\n"
    "  m              number of objectives\n"
    "  non_dominated  size of the non-dominated set (strict Pareto dominance, exact duplicates\n"
    "                 kept, no reference-point filter)\n"
    "  hypervolume    exact hypervolume w.r.t. the reference point (default the origin); points\n"
    "                 not strictly better than the reference in every objective add nothing\n"
    "  sparsity       sparsity of the NON-DOMINATED set: 1/(N-1) * sum over objectives of the\n"
    "                 squared gaps between consecutive sorted values (0 if fewer than 2 points)\n"
    "Options:\n"
    "  --ref r1,r2,...  reference point, one value per objective\n"
    "  -h, --help       this text\n"
    "Exit status: 0 on success, 2 on a usage error or malformed input (the message names the\n"
    "line).\n";

int fail(const std::string& msg) {
  std::cerr << "pgmorl_hv: " << msg << "\n(try pgmorl_hv --help)\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string file = "-";
  std::string ref_text;
  bool have_file = false, have_ref = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") {
      std::cout << kHelp;
      return 0;
    } else if (a == "--ref" || a.rfind("--ref=", 0) == 0) {
      if (a == "--ref") {
        if (i + 1 >= argc) return fail("--ref needs a value");
        ref_text = argv[++i];
      } else {
        ref_text = a.substr(6);
      }
      have_ref = true;
    } else if (a.size() > 1 && a[0] == '-' && !(a[1] >= '0' && a[1] <= '9') && a[1] != '.') {
      return fail("unknown option '" + a + "'");
    } else {
      if (have_file) return fail("more than one input file given ('" + file + "', '" + a + "')");
      file = a;
      have_file = true;
    }
  }
  try {
    pgmorl::Objectives ref;
    if (have_ref) ref = pgmorl::parseVector(ref_text, "--ref");
    pgmorl::Front front;
    if (file == "-") {
      front = pgmorl::parseFront(std::cin, "stdin");
    } else {
      std::ifstream in(file);
      if (!in) return fail("cannot open '" + file + "'");
      front = pgmorl::parseFront(in, file);
    }
    const std::size_t m = front.empty() ? ref.size() : front.front().size();
    if (have_ref && ref.size() != m) {
      return fail("--ref has " + std::to_string(ref.size()) + " values, the front has " +
                  std::to_string(m) + " objectives");
    }
    const pgmorl::Front nd = pgmorl::nonDominated(front);
    const double hv = pgmorl::hypervolume(front, ref);
    const double sp = pgmorl::sparsity(nd);
    std::printf("N = %zu\nm = %zu\nnon_dominated = %zu\nhypervolume = %.15g\nsparsity = %.15g\n",
                front.size(), m, nd.size(), hv, sp);
  } catch (const std::invalid_argument& e) {
    return fail(e.what());
  }
  return 0;
}
