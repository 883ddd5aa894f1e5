#pragma once
// Running mean / population variance of a vector quantity with the parallel-merge update
// (Chan et al.): mean 0, var 1, count 1e-4 at start, as the reference's RunningMeanStd.
#include <vector>

namespace pgmorl {

class RunningMeanStd {
 public:
  // `dim` components; mean 0, var 1, count 1e-4.
  explicit RunningMeanStd(int dim = 0);
  // Merges a batch of `rows` x dim() values (row-major); batch variance is the population one
  // (ddof 0). rows <= 0 does nothing. Allocation-free.
  void update(const double* batch, int rows);
  // out[i] = clip((x[i] - mean[i]) / sqrt(var[i] + 1e-8), -clip, clip), computed in double and
  // rounded to float; dim() values. Thread-safe (const).
  void normalize(const double* x, float* out, double clip = 10.0) const;
  // Same in double precision (used by evaluation).
  void normalize(const double* x, double* out, double clip = 10.0) const;
  // Number of components.
  int dim() const;
  // Throws std::invalid_argument("RunningMeanStd::validate: ...") unless mean/var sizes equal
  // dim, all values are finite, var >= 0 and count > 0.
  void validate() const;
  // Value equality of mean, var and count.
  bool operator==(const RunningMeanStd& o) const;

  std::vector<double> mean, var;  // [unit], [unit^2]; dim() entries each
  double count;                   // samples merged so far, starts at 1e-4 [-]
};

}  // namespace pgmorl
