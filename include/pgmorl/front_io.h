#pragma once
// Reading and writing fronts as text: one objective vector per line, numbers separated by commas
// and/or whitespace; '#' starts a comment; blank lines are skipped. Used by the pgmorl_hv tool
// and the replay/analysis tools. ROS-free, pure functions.
#include <iosfwd>
#include <string>
#include <vector>

#include "pgmorl/pareto.h"

namespace pgmorl {

// Parses a front. Every data line must hold the same number (>= 1) of finite numbers. On a
// malformed line throws std::invalid_argument("parseFront: <source> line <n>: <reason>") naming
// the 1-based line number and the offending token (not a number, NaN/inf, wrong column count).
Front parseFront(std::istream& in, const std::string& source = "input");
Front parseFrontString(const std::string& text, const std::string& source = "input");

// Parses one vector "r1,r2,..." (commas and/or whitespace) of finite numbers; throws
// std::invalid_argument("parseVector: <what>: <reason>") otherwise (also if empty).
std::vector<double> parseVector(const std::string& text, const std::string& what = "vector");

// Writes one line per point, comma-separated, with `decimals` digits after the point (the
// reference's objs.txt uses 6).
void writeFront(std::ostream& out, const Front& front, int decimals = 6);

}  // namespace pgmorl
