#pragma once
// The operator page's options (mimic_teleop --web HOST:PORT; docs/operator-page.md): the config's `web:`
// section (configs/paper.yaml documents every key) and what the command line sets (the address
// and the token).

#include <string>

#include "core/config.h"

namespace mimic::tools {

struct WebOptions {
  // From the command line: --web HOST:PORT (port 0 picks a free one, logged) and --web_token.
  std::string host;
  int port = 0;
  // Required for the stop, the resume and the streams (the page itself is open) when not
  // empty; on a non-loopback host an empty token is replaced by a generated one, printed at
  // start (ResolveWebToken).
  std::string token;

  // From `web:`.
  // Operator-view frames waiting for the page's encoder thread; a newer frame beyond this
  // drops the oldest (counted): the estimator never waits for the page.
  int frame_queue_capacity = 2;
  int jpeg_quality = 80;         // the live view's JPEG quality, 1..100
  double stream_max_fps = 15.0;  // at most this many view frames per second encoded [Hz]
  // The status (health, pose, commands, latency) is pushed to each page this often [s].
  double status_period_s = 0.2;
  int recent_commands = 10;  // the sent commands the page lists, newest first
  // HTTP worker threads: each open stream holds one (two per page: the view and the status).
  int worker_threads = 8;
  // Streams open at once (3 pages); one more is refused (503), so that at least two workers
  // are always free for the stop and the resume: at most worker_threads - 2.
  int max_streams = 6;
  // A stream whose client stopped reading is given up after this long [s] (the socket's
  // write timeout), freeing its worker.
  double client_write_timeout_s = 2.0;
  int generated_token_bytes = 16;  // a generated token's random bytes (hex: twice the chars)
};

// Throws core::Error naming the option ("web.NAME: ...") when a value is out of range.
void Validate(const WebOptions& options);

// Reads the `web:` section of a config (keys as the fields from `web:` above), validates it;
// throws core::Error naming the file and key.
WebOptions LoadWebOptions(const core::ConfigNode& node);

// "HOST:PORT" (an IPv6 host in brackets, "[::1]:8080"; ":PORT" is 127.0.0.1:PORT, loopback
// being the default) into options->host and ->port; throws
// core::Error naming `flag` when it does not parse or the port is outside 0..65535.
void ParseWebAddress(const std::string& address, const std::string& flag, WebOptions* options);

// True for a host only this machine can reach: localhost, 127.0.0.0/8, ::1.
bool IsLoopbackHost(const std::string& host);

// The token the page requires: options.token when given; on a non-loopback host without one,
// a random one of generated_token_bytes (hex); "" (none needed) on loopback without one.
std::string ResolveWebToken(const WebOptions& options);

}  // namespace mimic::tools
