// pgmorl_sim_mj20_inertials: prints, for every body of a model, the <inertial> element that the
// MuJoCo 2.0 (pre-2.1.1) capsule rule gives from the body's collision geoms (capsule = cylinder
// of radius r and length 2h + r; spheres exact), in shortest round-trip decimal form (full double
// precision; the 2.0 rule is the one the reference runtime used, docs/PROBLEMS.md "Models"). Used to write the explicit inertials of models/*.xml.
// Usage: pgmorl_sim_mj20_inertials <model.xml> <geom density [kg/m^3]> [total mass [kg], 0 = keep]
#include <mujoco/mujoco.h>

#include <cstdio>
#include <charconv>
#include <cstdlib>
#include <string>
#include <vector>

// shortest decimal text that reads back as exactly v
static std::string num(double v) {
  if (v == 0.0) return "0";
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, res.ptr);
}

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s <model.xml> <density> [total_mass]\n", argv[0]);
    return 2;
  }
  const double rho = std::atof(argv[2]);
  const double total_mass = argc > 3 ? std::atof(argv[3]) : 0.0;
  char err[1000] = "";
  mjModel* m = mj_loadXML(argv[1], nullptr, err, sizeof(err));
  if (!m) {
    std::fprintf(stderr, "cannot load %s: %s\n", argv[1], err);
    return 1;
  }
  const int nb = m->nbody;
  std::vector<double> mass(nb, 0.0), com(3 * nb, 0.0), inertia(9 * nb, 0.0);
  auto geomMass = [&](int g, double* I) {
    const double r = m->geom_size[3 * g], h = m->geom_size[3 * g + 1];
    double mg = 0.0;
    if (m->geom_type[g] == mjGEOM_CAPSULE) {
      const double L = 2 * h + r;
      mg = rho * mjPI * r * r * L;
      I[0] = I[1] = mg * (3 * r * r + L * L) / 12.0;
      I[2] = mg * r * r / 2.0;
    } else if (m->geom_type[g] == mjGEOM_SPHERE) {
      mg = rho * 4.0 / 3.0 * mjPI * r * r * r;
      I[0] = I[1] = I[2] = 0.4 * mg * r * r;
    } else {
      std::fprintf(stderr, "geom %d: only capsules and spheres are supported\n", g);
      std::exit(1);
    }
    return mg;
  };
  for (int g = 0; g < m->ngeom; ++g) {
    const int b = m->geom_bodyid[g];
    if (b == 0) continue;
    double I[3];
    const double mg = geomMass(g, I);
    mass[b] += mg;
    for (int i = 0; i < 3; ++i) com[3 * b + i] += mg * m->geom_pos[3 * g + i];
  }
  double total = 0.0;
  for (int b = 1; b < nb; ++b) {
    total += mass[b];
    for (int i = 0; i < 3; ++i) com[3 * b + i] /= mass[b];
  }
  for (int g = 0; g < m->ngeom; ++g) {
    const int b = m->geom_bodyid[g];
    if (b == 0) continue;
    double I[3], R[9], d[3];
    const double mg = geomMass(g, I);
    mju_quat2Mat(R, m->geom_quat + 4 * g);
    for (int i = 0; i < 3; ++i) d[i] = m->geom_pos[3 * g + i] - com[3 * b + i];
    const double d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        double v = 0.0;
        for (int k = 0; k < 3; ++k) v += R[3 * i + k] * I[k] * R[3 * j + k];
        inertia[9 * b + 3 * i + j] += v + mg * ((i == j ? d2 : 0.0) - d[i] * d[j]);
      }
  }
  const double s = total_mass > 0 ? total_mass / total : 1.0;
  for (int b = 1; b < nb; ++b) {
    const double* I = &inertia[9 * b];
    const char* name = mj_id2name(m, mjOBJ_BODY, b);
    std::printf("%s: <inertial pos=\"%s %s %s\" mass=\"%s\" fullinertia=\"%s %s %s %s %s %s\"/>\n",
                name ? name : "(unnamed)", num(com[3 * b]).c_str(), num(com[3 * b + 1]).c_str(),
                num(com[3 * b + 2]).c_str(), num(s * mass[b]).c_str(), num(s * I[0]).c_str(), num(s * I[4]).c_str(),
                num(s * I[8]).c_str(), num(s * I[1]).c_str(), num(s * I[2]).c_str(), num(s * I[5]).c_str());
  }
  mj_deleteModel(m);
  return 0;
}
