// The sums a declared problem shares with the C++ problem classes (declared_sums.h). Keep each
// loop's form identical to problems.cpp's: that identity is what makes them round alike.
#include "declared_sums.h"

#include <algorithm>

namespace pgmorl_sim {
namespace declared {

double sumSquares(const double* a, int n) {
  double s = 0.0;
  for (int i = 0; i < n; ++i) s += a[i] * a[i];
  return s;
}

double sumSquaresClamped(const double* a, const double* lo, const double* hi, int n) {
  double sq = 0.0;
  for (int i = 0; i < n; ++i) {
    const double c = std::min(std::max(a[i], lo[i]), hi[i]);
    sq += c * c;
  }
  return sq;
}

namespace {
template <int kAxis>
double com(const mjModel* m, const mjData* d) {
  double mx = 0.0, ms = 0.0;
  for (int b = 0; b < m->nbody; ++b) {
    mx += m->body_mass[b] * d->xipos[3 * b + kAxis];
    ms += m->body_mass[b];
  }
  return mx / ms;
}
}  // namespace

double centreOfMass(const mjModel* m, const mjData* d, int axis) {
  return axis == 0 ? com<0>(m, d) : axis == 1 ? com<1>(m, d) : com<2>(m, d);
}

}  // namespace declared
}  // namespace pgmorl_sim
