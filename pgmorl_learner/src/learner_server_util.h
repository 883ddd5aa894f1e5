// Small helpers shared by the learner_node's source files (message building, sizes).
#pragma once

#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

namespace pgmorl_learner
{
namespace detail
{
template <typename... Args>
std::string str(const Args&... args)
{
  std::ostringstream os;
  (os << ... << args);
  return os.str();
}

inline std::string formatVector(const std::vector<double>& v)
{
  std::ostringstream os;
  os << "(";
  for (size_t i = 0; i < v.size(); ++i)
    os << (i ? ", " : "") << v[i];
  os << ")";
  return os.str();
}

// bytes rounded up to whole MiB
inline uint64_t mib(uint64_t bytes)
{
  return (bytes + (uint64_t(1) << 20) - 1) >> 20;
}
}  // namespace detail
}  // namespace pgmorl_learner
