// Internal to pgmorl_envs: the sums a declared problem shares with the C++ problem classes.
#pragma once

#include <mujoco/mujoco.h>

namespace pgmorl_sim {
namespace declared {

// These loops are written exactly like their counterparts in problems.cpp and live in a file
// compiled with the same flags, so the compiler vectorises and fuses them the same way and they
// round like the built-ins do. (declared_problem.cpp itself is compiled without contraction.)

// sum of a[i]^2, i = 0..n-1, in index order (problems.cpp: sumSq)
double sumSquares(const double* a, int n);
// the same of a[i] clamped to [lo[i], hi[i]] (problems.cpp: Humanoid's energy term)
double sumSquaresClamped(const double* a, const double* lo, const double* hi, int n);
// whole-model centre of mass along `axis` (0, 1, 2): sum of body_mass * xipos over every body,
// world included, divided by the sum of the masses (problems.cpp: Humanoid::readProgress)
double centreOfMass(const mjModel* m, const mjData* d, int axis);

}  // namespace declared
}  // namespace pgmorl_sim
