#include "tools/teleop/inertial_line_source.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <glog/logging.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

#include "core/error.h"
#include "core/printable.h"
#include "robot/clock.h"

namespace mimic::tools {

namespace {

constexpr std::size_t kDatagramBytes = 65536;
constexpr std::size_t kLoggedLineChars = 80;
constexpr std::size_t kLoggedErrorChars = 200;
constexpr std::int64_t kLogMalformedEvery = 100;

bool BaudConstant(int baud, speed_t* speed) {
  switch (baud) {
    case 9600: *speed = B9600; return true;
    case 19200: *speed = B19200; return true;
    case 38400: *speed = B38400; return true;
    case 57600: *speed = B57600; return true;
    case 115200: *speed = B115200; return true;
    case 230400: *speed = B230400; return true;
    case 460800: *speed = B460800; return true;
    case 921600: *speed = B921600; return true;
    default: return false;
  }
}

std::string Errno() { return std::strerror(errno); }

}  // namespace

void Validate(const InertialLineOptions& o) {
  if (o.source.empty()) throw core::Error("imu.source: required (udp://HOST:PORT or a serial device path)");
  if (!(std::isfinite(o.latency_s) && o.latency_s >= 0.0)) throw core::Error("imu.latency_s: must be >= 0");
  if (!(std::isfinite(o.quaternion_norm_tolerance) && o.quaternion_norm_tolerance > 0.0)) {
    throw core::Error("imu.quaternion_norm_tolerance: must be > 0");
  }
  speed_t speed;
  if (!BaudConstant(o.serial_baud, &speed)) {
    throw core::Error("imu.serial_baud: " + std::to_string(o.serial_baud) +
                      " is not a standard rate (9600 ... 921600)");
  }
  if (o.udp_receive_buffer_bytes < 0) throw core::Error("imu.udp_receive_buffer_bytes: must be >= 0");
  if (o.max_line_bytes < 1) throw core::Error("imu.max_line_bytes: must be >= 1");
  if (!(std::isfinite(o.end_after_idle_s) && o.end_after_idle_s >= 0.0)) {
    throw core::Error("imu.end_after_idle_s: must be >= 0");
  }
  if (!(o.ranges.max_angular_rate_radps > 0.0 && o.ranges.max_specific_force_mps2 > 0.0)) {
    throw core::Error("sensor_ranges: the bounds must be > 0");
  }
  if (o.log_first_malformed < 0) throw core::Error("imu.log_first_malformed: must be >= 0");
  if (!(std::isfinite(o.poll_period_s) && o.poll_period_s > 0.0)) throw core::Error("imu.poll_period_s: must be > 0");
}

InertialLineProducer::InertialLineProducer(const InertialLineOptions& options) : options_(options) {
  Validate(options_);
  latency_ns_ = core::SecondsToNanoseconds(options_.latency_s);
  std::string host;
  int port = 0;
  udp_ = ParseUdpUrl(options_.source, &host, &port);
  if (udp_) {
    OpenUdp(host, port);
  } else {
    OpenSerial();
  }
}

void InertialLineProducer::OpenUdp(const std::string& host, int port) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_DGRAM;
  hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
  addrinfo* found = nullptr;
  const int rc = getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &found);
  if (rc != 0) throw core::Error(options_.source + ": cannot resolve '" + host + "': " + gai_strerror(rc));
  std::string why = "no address";
  for (addrinfo* a = found; a != nullptr && fd_ < 0; a = a->ai_next) {
    const int fd = socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC, a->ai_protocol);
    if (fd < 0) {
      why = Errno();
      continue;
    }
    if (options_.udp_receive_buffer_bytes > 0) {
      const int bytes = options_.udp_receive_buffer_bytes;
      setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &bytes, sizeof(bytes));  // best effort
    }
    if (bind(fd, a->ai_addr, a->ai_addrlen) != 0) {
      why = Errno();
      close(fd);
      continue;
    }
    fd_ = fd;
  }
  freeaddrinfo(found);
  if (fd_ < 0) throw core::Error(options_.source + ": cannot bind: " + why);
  sockaddr_storage bound{};
  socklen_t length = sizeof(bound);
  if (getsockname(fd_, reinterpret_cast<sockaddr*>(&bound), &length) == 0) {
    bound_port_ = bound.ss_family == AF_INET6 ? ntohs(reinterpret_cast<sockaddr_in6*>(&bound)->sin6_port)
                                              : ntohs(reinterpret_cast<sockaddr_in*>(&bound)->sin_port);
  }
  LOG(INFO) << name() << ": listening on port " << bound_port_;
}

void InertialLineProducer::OpenSerial() {
  fd_ = open(options_.source.c_str(), O_RDONLY | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) throw core::Error(options_.source + ": cannot open the serial device: " + Errno());
  termios tty{};
  if (!isatty(fd_) || tcgetattr(fd_, &tty) != 0) {
    close(fd_);
    fd_ = -1;
    throw core::Error(options_.source + ": not a terminal device (expected udp://HOST:PORT or a serial tty)");
  }
  cfmakeraw(&tty);
  tty.c_cflag |= CLOCAL | CREAD;
  tty.c_cc[VMIN] = 0;
  tty.c_cc[VTIME] = 0;
  speed_t speed = B115200;
  BaudConstant(options_.serial_baud, &speed);
  cfsetispeed(&tty, speed);
  cfsetospeed(&tty, speed);
  if (tcsetattr(fd_, TCSANOW, &tty) != 0) {
    const std::string why = Errno();
    close(fd_);
    fd_ = -1;
    throw core::Error(options_.source + ": cannot set raw mode: " + why);
  }
}

InertialLineProducer::~InertialLineProducer() {
  if (fd_ >= 0) close(fd_);
}

bool InertialLineProducer::HandleLine(std::string_view line, core::Timestamp_ns arrival_ns, SampleSink* sink) {
  ++line_number_;
  ParsedInertialLine parsed;
  std::string error;
  if (static_cast<int>(line.size()) > options_.max_line_bytes) {
    error = "longer than " + std::to_string(options_.max_line_bytes) + " bytes";
  } else if (ParseInertialLine(line, options_.quaternion_norm_tolerance, &parsed, &error) &&
             parsed.kind == ParsedInertialLine::Kind::kInertial) {
    // A well-formed line with an implausible reading is as useless as a malformed one.
    error = core::InertialSampleProblem(parsed.inertial, options_.ranges);
  }
  if (!error.empty()) {
    ++malformed_;
    sink->CountMalformed();
    if (malformed_ <= options_.log_first_malformed || malformed_ % kLogMalformedEvery == 0) {
      // The sender's bytes escaped: a line may carry binary or terminal escape sequences.
      LOG(WARNING) << name() << ": line " << line_number_ << ": " << core::Printable(error, kLoggedErrorChars)
                   << " (dropped; " << malformed_ << " malformed so far): '"
                   << core::Printable(line, kLoggedLineChars) << "'";
    }
    return true;
  }
  switch (parsed.kind) {
    case ParsedInertialLine::Kind::kSkip: return true;
    case ParsedInertialLine::Kind::kEnd: return false;
    case ParsedInertialLine::Kind::kInertial:
      if (options_.timestamps == LiveTimestamps::kArrival) parsed.inertial.t_ns = arrival_ns - latency_ns_;
      return sink->Push(parsed.inertial);
    case ParsedInertialLine::Kind::kOrientation:
      if (options_.timestamps == LiveTimestamps::kArrival) parsed.orientation.t_ns = arrival_ns - latency_ns_;
      return sink->Push(parsed.orientation);
  }
  return true;
}

void InertialLineProducer::Run(SampleSink* sink) {
  if (udp_) {
    RunUdp(sink);
  } else {
    RunSerial(sink);
  }
}

InertialLineProducer::PollOutcome InertialLineProducer::PollInput(core::Timestamp_ns last_data_ns,
                                                                 SampleSink* sink) const {
  const int poll_ms = std::max(1, static_cast<int>(std::lround(options_.poll_period_s * 1e3)));
  pollfd p{fd_, POLLIN, 0};
  const int ready = poll(&p, 1, poll_ms);
  if (ready < 0 && errno != EINTR) {
    sink->PushError(name() + ": poll: " + Errno());
    return PollOutcome::kEnd;
  }
  if (ready > 0) return PollOutcome::kReady;
  if (options_.end_after_idle_s > 0.0 && last_data_ns != 0 &&
      robot::SteadyNow_ns() - last_data_ns >= core::SecondsToNanoseconds(options_.end_after_idle_s)) {
    LOG(INFO) << name() << ": no data for " << options_.end_after_idle_s << " s; ending";
    return PollOutcome::kEnd;
  }
  return PollOutcome::kIdle;
}

void InertialLineProducer::RunUdp(SampleSink* sink) {
  std::vector<char> buffer(kDatagramBytes);
  core::Timestamp_ns last_data_ns = 0;
  while (!sink->stopping()) {
    const PollOutcome polled = PollInput(last_data_ns, sink);
    if (polled == PollOutcome::kEnd) return;
    if (polled == PollOutcome::kIdle) continue;
    const ssize_t n = recv(fd_, buffer.data(), buffer.size(), 0);
    if (n < 0) {
      if (errno == EINTR || errno == EAGAIN) continue;
      sink->PushError(name() + ": recv: " + Errno());
      return;
    }
    const core::Timestamp_ns arrival_ns = sink->MarkArrival();
    last_data_ns = arrival_ns;
    std::string_view datagram(buffer.data(), static_cast<std::size_t>(n));
    bool go_on = true;
    while (go_on && !datagram.empty()) {
      const std::size_t newline = datagram.find('\n');
      const std::string_view line = datagram.substr(0, newline);
      go_on = HandleLine(line, arrival_ns, sink);
      datagram = newline == std::string_view::npos ? std::string_view() : datagram.substr(newline + 1);
    }
    sink->Commit();
    if (!go_on) return;  // "end", or stopping
  }
}

void InertialLineProducer::RunSerial(SampleSink* sink) {
  constexpr std::size_t kReadBytes = 4096;
  char chunk[kReadBytes];
  std::string pending;
  bool overlong = false;  // discarding the rest of an overlong line
  core::Timestamp_ns last_data_ns = 0;
  while (!sink->stopping()) {
    const PollOutcome polled = PollInput(last_data_ns, sink);
    if (polled == PollOutcome::kEnd) return;
    if (polled == PollOutcome::kIdle) continue;
    const ssize_t n = read(fd_, chunk, sizeof(chunk));
    if (n == 0 || (n < 0 && errno == EIO)) {
      LOG(INFO) << name() << ": the device closed";
      return;
    }
    if (n < 0) {
      if (errno == EINTR || errno == EAGAIN) continue;
      sink->PushError(name() + ": read: " + Errno());
      return;
    }
    const core::Timestamp_ns arrival_ns = sink->MarkArrival();
    last_data_ns = arrival_ns;
    bool go_on = true;
    for (ssize_t i = 0; i < n && go_on; ++i) {
      const char c = chunk[i];
      if (c != '\n') {
        if (overlong) continue;
        pending.push_back(c);
        if (static_cast<int>(pending.size()) > options_.max_line_bytes) {
          go_on = HandleLine(pending, arrival_ns, sink);  // counted as malformed
          pending.clear();
          overlong = true;
        }
        continue;
      }
      if (!overlong) go_on = HandleLine(pending, arrival_ns, sink);
      pending.clear();
      overlong = false;
    }
    sink->Commit();
    if (!go_on) return;
  }
}

}  // namespace mimic::tools
