#include "tools/teleop/web_options.h"

#include <cmath>
#include <cstdio>
#include <random>

#include "core/error.h"

namespace mimic::tools {

namespace {

constexpr int kMaxPort = 65535;
constexpr int kMaxJpegQuality = 100;
constexpr char kDefaultHost[] = "127.0.0.1";
// Workers no stream may take: the stop and the resume are always answered at once.
constexpr int kFreeWorkers = 2;

[[noreturn]] void FailOption(const std::string& name, const std::string& message) {
  throw core::Error("web." + name + ": " + message);
}

void RequirePositive(const std::string& name, double value) {
  if (!(std::isfinite(value) && value > 0.0)) FailOption(name, "must be a positive number");
}

void RequireAtLeast(const std::string& name, int value, int lo) {
  if (value < lo) FailOption(name, "must be at least " + std::to_string(lo));
}

}  // namespace

void Validate(const WebOptions& o) {
  RequireAtLeast("frame_queue_capacity", o.frame_queue_capacity, 1);
  if (o.jpeg_quality < 1 || o.jpeg_quality > kMaxJpegQuality) FailOption("jpeg_quality", "must be in 1..100");
  RequirePositive("stream_max_fps", o.stream_max_fps);
  RequirePositive("status_period_s", o.status_period_s);
  RequireAtLeast("recent_commands", o.recent_commands, 1);
  RequireAtLeast("worker_threads", o.worker_threads, 3);
  RequireAtLeast("max_streams", o.max_streams, 1);
  if (o.max_streams > o.worker_threads - kFreeWorkers) {
    FailOption("max_streams", "at most worker_threads - 2 (two workers stay free for stop and resume)");
  }
  RequirePositive("client_write_timeout_s", o.client_write_timeout_s);
  RequireAtLeast("generated_token_bytes", o.generated_token_bytes, 8);
}

WebOptions LoadWebOptions(const core::ConfigNode& node) {
  WebOptions o;
  o.frame_queue_capacity =
      node.GetInt("frame_queue_capacity", o.frame_queue_capacity, core::Range::AtLeast(1));
  o.jpeg_quality = node.GetInt("jpeg_quality", o.jpeg_quality, core::Range::Between(1, kMaxJpegQuality));
  o.stream_max_fps = node.GetDouble("stream_max_fps", o.stream_max_fps, core::Range::Positive());
  o.status_period_s = node.GetDouble("status_period_s", o.status_period_s, core::Range::Positive());
  o.recent_commands = node.GetInt("recent_commands", o.recent_commands, core::Range::AtLeast(1));
  o.worker_threads = node.GetInt("worker_threads", o.worker_threads, core::Range::AtLeast(3));
  o.max_streams = node.GetInt("max_streams", o.max_streams, core::Range::AtLeast(1));
  o.client_write_timeout_s =
      node.GetDouble("client_write_timeout_s", o.client_write_timeout_s, core::Range::Positive());
  o.generated_token_bytes =
      node.GetInt("generated_token_bytes", o.generated_token_bytes, core::Range::AtLeast(8));
  try {
    Validate(o);
  } catch (const core::Error& e) {
    throw core::Error(node.file() + ": " + e.what());
  }
  return o;
}

void ParseWebAddress(const std::string& address, const std::string& flag, WebOptions* options) {
  const auto fail = [&](const std::string& why) {
    throw core::Error(flag + " " + address + ": " + why + " (expected HOST:PORT, e.g. 127.0.0.1:8080)");
  };
  const std::size_t colon = address.rfind(':');
  if (colon == std::string::npos || colon + 1 == address.size()) fail("no HOST:PORT");
  std::string host = address.substr(0, colon);
  if (host.empty()) {
    host = kDefaultHost;  // ":PORT": loopback, the safe default
  } else if (host.front() == '[') {
    if (host.back() != ']' || host.size() < 3) fail("an IPv6 host needs both brackets");
    host = host.substr(1, host.size() - 2);
  } else if (host.find(':') != std::string::npos) {
    fail("an IPv6 host must be in brackets");
  }
  const std::string port_text = address.substr(colon + 1);
  if (port_text.find_first_not_of("0123456789") != std::string::npos || port_text.size() > 5) {
    fail("the port is not a number");
  }
  const int port = std::stoi(port_text);
  if (port > kMaxPort) fail("the port is beyond 65535");
  options->host = host;
  options->port = port;
}

bool IsLoopbackHost(const std::string& host) {
  return host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

std::string ResolveWebToken(const WebOptions& options) {
  if (!options.token.empty() || IsLoopbackHost(options.host)) return options.token;
  std::random_device random;  // the OS's entropy: a token must not be guessable from a seed
  std::string token;
  for (int i = 0; i < options.generated_token_bytes; ++i) {
    char hex[3];
    std::snprintf(hex, sizeof(hex), "%02x", static_cast<unsigned>(random() & 0xffu));
    token += hex;
  }
  return token;
}

}  // namespace mimic::tools
