// Text reading/writing of fronts (one objective vector per line) for tools and replay.
#include "pgmorl/front_io.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <istream>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace pgmorl {

namespace {

std::string trim(const std::string& s) {
  const char* ws = " \t\r\n\f\v";
  const auto b = s.find_first_not_of(ws);
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(ws) - b + 1);
}

// Splits a line into number fields: by commas if it has any (each field trimmed, empty fields
// kept so they are reported), else by whitespace.
std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> out;
  if (line.find(',') != std::string::npos) {
    std::string f;
    std::istringstream ss(line);
    while (std::getline(ss, f, ',')) out.push_back(trim(f));
    if (!line.empty() && line.back() == ',') out.push_back("");
  } else {
    std::istringstream ss(line);
    std::string f;
    while (ss >> f) out.push_back(f);
  }
  return out;
}

// Parses one field as a finite double; on failure returns the reason (empty on success).
std::string toNumber(const std::string& tok, double& value) {
  if (tok.empty()) return "empty field";
  const char* s = tok.c_str();
  char* end = nullptr;
  value = std::strtod(s, &end);
  if (end == s || *end != '\0') return "'" + tok + "' is not a number";
  if (!std::isfinite(value)) return "'" + tok + "' is not finite";
  return "";
}

}  // namespace

Front parseFront(std::istream& in, const std::string& source) {
  Front front;
  std::string line;
  std::size_t lineno = 0, first_line = 0;
  while (std::getline(in, line)) {
    ++lineno;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    line = trim(line);
    if (line.empty()) continue;
    const std::string where =
        "parseFront: " + source + " line " + std::to_string(lineno) + ": ";
    Objectives p;
    for (const std::string& tok : fields(line)) {
      double v = 0.0;
      const std::string err = toNumber(tok, v);
      if (!err.empty()) throw std::invalid_argument(where + err);
      p.push_back(v);
    }
    if (!front.empty() && p.size() != front.front().size()) {
      throw std::invalid_argument(where + std::to_string(p.size()) + " values, but line " +
                                  std::to_string(first_line) + " has " +
                                  std::to_string(front.front().size()));
    }
    if (front.empty()) first_line = lineno;
    front.push_back(std::move(p));
  }
  if (in.bad()) throw std::invalid_argument("parseFront: " + source + ": read error");
  return front;
}

Front parseFrontString(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  return parseFront(in, source);
}

std::vector<double> parseVector(const std::string& text, const std::string& what) {
  const std::string t = trim(text);
  if (t.empty()) throw std::invalid_argument("parseVector: " + what + ": empty");
  std::vector<double> out;
  for (const std::string& tok : fields(t)) {
    double v = 0.0;
    const std::string err = toNumber(tok, v);
    if (!err.empty()) throw std::invalid_argument("parseVector: " + what + ": " + err);
    out.push_back(v);
  }
  return out;
}

void writeFront(std::ostream& out, const Front& front, int decimals) {
  char buf[64];
  for (const auto& p : front) {
    for (std::size_t k = 0; k < p.size(); ++k) {
      std::snprintf(buf, sizeof(buf), "%.*f", decimals, p[k]);
      out << (k ? "," : "") << buf;
    }
    out << '\n';
  }
}

}  // namespace pgmorl
