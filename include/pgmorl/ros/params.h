// Reading one parameter of a node, the same way in every node: a missing required key, or a key of
// the wrong type, is an std::invalid_argument that names the node, the full key and what was found.
// Integers must be written as integers (roscpp would round 2.5 to 3); a floating-point parameter
// also takes an integer; a string where a number was expected gets the YAML 1.1 hint (1.0e6 is a
// string there, 1.0e+6 a number).
#pragma once

#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <ros/node_handle.h>
#include <xmlrpcpp/XmlRpcValue.h>

namespace pgmorl
{
namespace detail
{
template <typename T>
const char* expectedType()
{
  if constexpr (std::is_same_v<T, int>)
    return "an integer";
  else if constexpr (std::is_same_v<T, double>)
    return "a number";
  else if constexpr (std::is_same_v<T, std::string>)
    return "a string";
  else if constexpr (std::is_same_v<T, bool>)
    return "a boolean";
  else if constexpr (std::is_same_v<T, std::vector<std::string>>)
    return "a list of strings";
  else
    return "of the expected type";
}

inline std::string shownParam(XmlRpc::XmlRpcValue& v)
{
  std::string shown = v.valid() ? v.toXml() : "?";
  if (shown.size() > 80)
    shown = shown.substr(0, 80) + "...";
  return shown;
}
}  // namespace detail

// Reads `key` (relative to nh) into out. Returns false, out unchanged, when the key is missing and
// not required; throws std::invalid_argument("<who>: ...") when it is missing and required, or has
// the wrong type. `missing_hint` is appended to the message of a missing required key.
template <typename T>
bool readParam(const ros::NodeHandle& nh, const std::string& key, T& out, bool required, const std::string& who,
               const std::string& missing_hint = "")
{
  XmlRpc::XmlRpcValue v;
  if (!nh.getParam(key, v))
  {
    if (required)
      throw std::invalid_argument(who + ": required parameter " + nh.resolveName(key) + " is missing" + missing_hint);
    return false;
  }
  bool ok;
  if constexpr (std::is_same_v<T, int>)
  {
    ok = v.getType() == XmlRpc::XmlRpcValue::TypeInt;
    if (ok)
      out = static_cast<int>(v);
  }
  else
  {
    ok = nh.getParam(key, out);
  }
  if (!ok)
  {
    const bool number = std::is_same_v<T, int> || std::is_same_v<T, double>;
    throw std::invalid_argument(
        who + ": parameter " + nh.resolveName(key) + " is not " + detail::expectedType<T>() +
        " (it has the wrong type: " + detail::shownParam(v) + ")" +
        (number && v.getType() == XmlRpc::XmlRpcValue::TypeString ?
             " (a string; note YAML 1.1 reads 1.0e6 as a string, write 1.0e+6)" :
             ""));
  }
  return true;
}
}  // namespace pgmorl
