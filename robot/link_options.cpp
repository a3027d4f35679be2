#include "robot/link_options.h"

#include <charconv>
#include <utility>

namespace mimic::robot {

using core::Range;

namespace {
constexpr char kScheme[] = "tcp://";
constexpr int kMaxPort = 65535;
constexpr int kMinWriteBufferBytes = 4096;  // several messages of the longest size
}  // namespace

bool ParseRobotAddress(const std::string& text, RobotAddress* address, std::string* error) {
  std::string rest = text;
  const std::string scheme = kScheme;
  if (rest.compare(0, scheme.size(), scheme) == 0) {
    rest = rest.substr(scheme.size());
  } else if (rest.find("://") != std::string::npos) {
    *error = "address '" + text + "': only tcp:// is supported";
    return false;
  }
  std::string host;
  std::string port_text;
  if (!rest.empty() && rest[0] == '[') {
    const auto close = rest.find(']');
    if (close == std::string::npos || close + 1 >= rest.size() || rest[close + 1] != ':') {
      *error = "address '" + text + "': expected [IPV6]:PORT";
      return false;
    }
    host = rest.substr(1, close - 1);
    port_text = rest.substr(close + 2);
  } else {
    const auto colon = rest.rfind(':');
    if (colon == std::string::npos) {
      *error = "address '" + text + "': missing ':PORT'";
      return false;
    }
    host = rest.substr(0, colon);
    port_text = rest.substr(colon + 1);
  }
  if (host.empty()) {
    *error = "address '" + text + "': missing host";
    return false;
  }
  int port = -1;
  const auto result = std::from_chars(port_text.data(), port_text.data() + port_text.size(), port);
  if (port_text.empty() || result.ec != std::errc() ||
      result.ptr != port_text.data() + port_text.size() || port < 0 || port > kMaxPort) {
    *error = "address '" + text + "': port '" + port_text + "' is not a number in [0, 65535]";
    return false;
  }
  address->host = host;
  address->port = port;
  return true;
}

std::string FormatRobotAddress(const RobotAddress& address) {
  const bool ipv6 = address.host.find(':') != std::string::npos;
  return std::string(kScheme) + (ipv6 ? "[" + address.host + "]" : address.host) + ":" +
         std::to_string(address.port);
}

namespace {

// The first inconsistency: the key it is in and what is wrong; an empty key when none.
std::pair<std::string, std::string> FindProblem(const LinkOptions& o) {
  RobotAddress address;
  std::string error;
  if (!ParseRobotAddress(o.address, &address, &error)) return {"address", error};
  if (address.port == 0) return {"address", "port 0 cannot be connected to"};
  if (o.reconnect_min_s > o.reconnect_max_s) {
    return {"reconnect_max_s", "must be at least reconnect_min_s"};
  }
  if (o.heartbeat_period_s >= o.response_timeout_s) {
    return {"heartbeat_period_s", "must be below response_timeout_s"};
  }
  return {"", ""};
}

}  // namespace

std::string ValidateLinkOptions(const LinkOptions& o) {
  const auto [key, message] = FindProblem(o);
  return key.empty() ? "" : key + ": " + message;
}

LinkOptions LoadLinkOptions(const core::ConfigNode& node) {
  LinkOptions o;
  o.address = node.GetString("address", o.address);
  o.connect_timeout_s = node.GetDouble("connect_timeout_s", o.connect_timeout_s, Range::Positive());
  o.reconnect_min_s = node.GetDouble("reconnect_min_s", o.reconnect_min_s, Range::Positive());
  o.reconnect_max_s = node.GetDouble("reconnect_max_s", o.reconnect_max_s, Range::Positive());
  o.heartbeat_period_s =
      node.GetDouble("heartbeat_period_s", o.heartbeat_period_s, Range::Positive());
  o.response_timeout_s =
      node.GetDouble("response_timeout_s", o.response_timeout_s, Range::Positive());
  o.shutdown_timeout_s =
      node.GetDouble("shutdown_timeout_s", o.shutdown_timeout_s, Range::Positive());
  o.estimator_timeout_s =
      node.GetDouble("estimator_timeout_s", o.estimator_timeout_s, Range::Positive());
  o.max_write_buffer_bytes = node.GetInt("max_write_buffer_bytes", o.max_write_buffer_bytes,
                                         Range::AtLeast(kMinWriteBufferBytes));
  const auto [key, message] = FindProblem(o);
  if (!key.empty()) node.Fail(key, message);
  return o;
}

}  // namespace mimic::robot
