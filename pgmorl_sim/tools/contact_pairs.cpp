// pgmorl_sim_contact_pairs: writes a model with a generated <contact> block of explicit <pair>
// elements and `<option collision="predefined"/>` that produce the same contacts as MuJoCo 2.2.2's
// dynamic collision detection, so that the engine can skip the broad phase (bounding-box sweep along
// the principal axis, a qsort of the body pairs and an eigen-decomposition per call: ~7 % of a hopper
// rollout's profile; env steps 1.2-1.3x faster with the pairs, bench_contact_pairs).
//
// Pairs: every geom pair the dynamic filter admits, in the order the dynamic path tests them
// (body pairs ascending by (lower body id, higher body id), geoms in id order within a body):
//   - contype/conaffinity compatible: (contype1 & conaffinity2) || (contype2 & conaffinity1);
//   - not on the same weld body (bodies joined without joints count as one; the world is body 0);
//   - not parent and child weld bodies unless one is the world (the filterparent rule);
//   - not an excluded body pair (<exclude>).
// Parameters: the mixing rules of dynamic contacts (equal priorities only): condim = max,
// friction = element-wise max (written as the pair's 5 values t t s r r), margin = max, gap = max,
// solref / solimp = the solmix-weighted mean (mix = solmix1 / (solmix1 + solmix2)), all in shortest
// round-trip decimals so the compiled pair holds exactly the dynamic contact's double values.
// Order: the compiler sorts pairs by body-pair signature with an unstable sort, so the order within
// one body pair is not the file's. The tool compiles once, reads the permutation the compiler applied
// and writes the pairs so that the compiled order is the dynamic path's (checked by compiling again).
// test_contact_pairs checks the result against the dynamic engine bit for bit.
// Usage: pgmorl_sim_contact_pairs <model.xml> [-o out.xml]
//   Writes the model with the block (between BEGIN/END markers, after </worldbody>) and
//   collision="predefined" in <option>; a block already present is regenerated.
#include <mujoco/mujoco.h>

#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "predefined_contacts.h"

static std::string num(double v) {
  if (v == 0.0) return "0";
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, res.ptr);
}


namespace {
struct Pair { int b1, b2, g1, g2; };

mjModel* compile(const std::string& xml, const std::string& dir, std::string& err) {
  // written next to the source model, so that relative file references (none today) would resolve
  const std::string path = dir + "/.pgmorl_contact_pairs_" + std::to_string(getpid()) + ".xml";
  std::ofstream(path) << xml;
  char buf[1000] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, buf, sizeof(buf));
  std::remove(path.c_str());
  err = buf;
  return m;
}

// the geom pairs of the dynamic filter, in the dynamic path's order
std::vector<Pair> dynamicPairs(const mjModel* m) {
  const bool filterparent = !(m->opt.disableflags & mjDSBL_FILTERPARENT);
  auto weld = [&](int b) { return m->body_weldid[b]; };
  auto weldParent = [&](int b) { return m->body_weldid[m->body_parentid[weld(b)]]; };
  auto excluded = [&](int b1, int b2) {
    for (int i = 0; i < m->nexclude; ++i) {
      const int s = m->exclude_signature[i];
      if (s == ((b1 << 16) + b2) || s == ((b2 << 16) + b1)) return true;
    }
    return false;
  };
  std::vector<Pair> pairs;
  for (int g1 = 0; g1 < m->ngeom; ++g1)
    for (int g2 = g1 + 1; g2 < m->ngeom; ++g2) {
      if (!((m->geom_contype[g1] & m->geom_conaffinity[g2]) || (m->geom_contype[g2] & m->geom_conaffinity[g1])))
        continue;
      const int b1 = m->geom_bodyid[g1], b2 = m->geom_bodyid[g2];
      const int w1 = weld(b1), w2 = weld(b2);
      if (w1 == w2) continue;
      if (filterparent && w1 != 0 && w2 != 0 && (w1 == weldParent(b2) || w2 == weldParent(b1))) continue;
      if (excluded(b1, b2)) continue;
      Pair p{b1, b2, g1, g2};
      if (p.b1 > p.b2) { std::swap(p.b1, p.b2); std::swap(p.g1, p.g2); }
      pairs.push_back(p);
    }
  std::stable_sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) {
    return a.b1 != b.b1 ? a.b1 < b.b1 : a.b2 != b.b2 ? a.b2 < b.b2 : a.g1 != b.g1 ? a.g1 < b.g1 : a.g2 < b.g2;
  });
  return pairs;
}

// one <pair> line with the dynamic mixing rules; empty string + message on an unsupported pair
std::string pairLine(const mjModel* m, const Pair& p, std::string& err) {
  const int a = p.g1, b = p.g2;
  if (m->geom_priority[a] != m->geom_priority[b]) {
    err = "geoms " + std::to_string(a) + " and " + std::to_string(b) + " have different priorities (not supported)";
    return "";
  }
  const char* na = mj_id2name(m, mjOBJ_GEOM, a);
  const char* nb = mj_id2name(m, mjOBJ_GEOM, b);
  if (!na || !nb) {
    err = "geoms " + std::to_string(a) + " and " + std::to_string(b) + " must be named to be written as a pair";
    return "";
  }
  const double s1 = m->geom_solmix[a], s2 = m->geom_solmix[b];
  double mix = 0.5;
  if (s1 >= mjMINVAL && s2 >= mjMINVAL) mix = s1 / (s1 + s2);
  else if (s1 < mjMINVAL && s2 >= mjMINVAL) mix = 0.0;
  else if (s1 >= mjMINVAL && s2 < mjMINVAL) mix = 1.0;
  const int condim = std::max(m->geom_condim[a], m->geom_condim[b]);
  double f[3];
  for (int i = 0; i < 3; ++i) f[i] = std::max(m->geom_friction[3 * a + i], m->geom_friction[3 * b + i]);
  double sr[mjNREF], si[mjNIMP];
  for (int i = 0; i < mjNREF; ++i) sr[i] = mix * m->geom_solref[mjNREF * a + i] + (1 - mix) * m->geom_solref[mjNREF * b + i];
  for (int i = 0; i < mjNIMP; ++i) si[i] = mix * m->geom_solimp[mjNIMP * a + i] + (1 - mix) * m->geom_solimp[mjNIMP * b + i];
  return "    <pair geom1=\"" + std::string(na) + "\" geom2=\"" + nb + "\" condim=\"" + std::to_string(condim) +
         "\" friction=\"" + num(f[0]) + " " + num(f[0]) + " " + num(f[1]) + " " + num(f[2]) + " " + num(f[2]) +
         "\" solref=\"" + num(sr[0]) + " " + num(sr[1]) + "\" solimp=\"" + num(si[0]) + " " + num(si[1]) + " " +
         num(si[2]) + " " + num(si[3]) + " " + num(si[4]) + "\" margin=\"" +
         num(std::max(m->geom_margin[a], m->geom_margin[b])) + "\" gap=\"" +
         num(std::max(m->geom_gap[a], m->geom_gap[b])) + "\"/>\n";
}

std::string block(const std::vector<std::string>& lines) {
  std::string s = std::string(pgmorl_sim_tools::kPairsBegin) + ": the " + std::to_string(lines.size()) +
                  " geom pairs of MuJoCo's dynamic collision filter,\n       with its mixed contact parameters and "
                  "in its order, so collision=\"predefined\" skips the broad phase -->\n  <contact>\n";
  for (const auto& l : lines) s += l;
  return s + "  </contact>\n" + pgmorl_sim_tools::kPairsEnd;
}

// compiled pair k -> (geom1, geom2) as a sorted key, to match file lines with compiled pairs
std::pair<int, int> key(int g1, int g2) { return {std::min(g1, g2), std::max(g1, g2)}; }
}  // namespace

int main(int argc, char** argv) {
  std::string in_path, out_path;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-o" && i + 1 < argc) out_path = argv[++i];
    else if (in_path.empty() && !a.empty() && a[0] != '-') in_path = a;
    else in_path.clear(), i = argc;
  }
  if (in_path.empty()) {
    std::fprintf(stderr, "usage: %s <model.xml> [-o out.xml]\n", argv[0]);
    return 2;
  }
  std::ifstream in(in_path);
  if (!in) {
    std::fprintf(stderr, "%s: cannot read %s\n", argv[0], in_path.c_str());
    return 1;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string dir = in_path.find('/') == std::string::npos ? "." : in_path.substr(0, in_path.rfind('/'));
  try {
    const std::string dyn_xml = pgmorl_sim_tools::withDynamicCollision(ss.str());
    std::string err;
    mjModel* m = compile(dyn_xml, dir, err);
    if (!m) throw std::runtime_error("cannot compile " + in_path + ": " + err);
    if (m->npair > 0 || m->opt.collision != mjCOL_ALL)
      throw std::runtime_error(in_path + " has its own <pair> elements or collision option; not supported");
    const std::vector<Pair> want = dynamicPairs(m);
    std::vector<std::string> lines;
    for (const Pair& p : want) {
      lines.push_back(pairLine(m, p, err));
      if (lines.back().empty()) throw std::runtime_error(err);
    }
    mj_deleteModel(m);
    // compile with the pairs in the wanted order, read the compiler's permutation, invert it
    std::vector<size_t> order(want.size());  // file line j holds lines[order[j]]
    for (size_t j = 0; j < order.size(); ++j) order[j] = j;
    auto text = [&] {
      std::vector<std::string> l;
      for (size_t j : order) l.push_back(lines[j]);
      return pgmorl_sim_tools::withPredefinedPairs(dyn_xml, block(l));
    };
    for (int attempt = 0; attempt < 2; ++attempt) {
      mjModel* c = compile(text(), dir, err);
      if (!c) throw std::runtime_error("cannot compile the model with pairs: " + err);
      if (c->npair != static_cast<int>(want.size())) throw std::runtime_error("compiled pair count differs");
      std::vector<size_t> pi(want.size(), want.size());  // compiled pair k came from file line pi[k]
      bool in_order = true;
      for (int k = 0; k < c->npair; ++k) {
        const auto kk = key(c->pair_geom1[k], c->pair_geom2[k]);
        for (size_t j = 0; j < order.size(); ++j)
          if (key(want[order[j]].g1, want[order[j]].g2) == kk) pi[k] = j;
        if (pi[k] == want.size()) throw std::runtime_error("cannot match compiled pair " + std::to_string(k));
        if (key(want[k].g1, want[k].g2) != kk) in_order = false;
      }
      mj_deleteModel(c);
      if (in_order) {
        const std::string out = text();
        if (out_path.empty()) {
          std::fputs(out.c_str(), stdout);
        } else {
          std::ofstream f(out_path);
          f << out;
          if (!f) throw std::runtime_error("cannot write " + out_path);
          std::fprintf(stderr, "%s: wrote %s with %zu contact pairs\n", argv[0], out_path.c_str(), want.size());
        }
        return 0;
      }
      // the permutation depends only on the signatures, which reordering within a body pair keeps:
      // compiled k = file line pi[k]; put want[k] on line pi[k]
      std::vector<size_t> next(order.size());
      for (size_t k = 0; k < pi.size(); ++k) next[pi[k]] = k;
      order = next;
    }
    throw std::runtime_error("the compiler's pair order could not be matched to the dynamic order");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", argv[0], e.what());
    return 1;
  }
}
