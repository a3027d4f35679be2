#pragma once
// The inertial sensors over a text line stream, for LiveSensorSource (docs/live-sources.md):
//   imu,<t_ns>,<wx>,<wy>,<wz>,<ax>,<ay>,<az>   angular rate [rad/s], specific force [m/s^2], in S
//   orient,<t_ns>,<qw>,<qx>,<qy>,<qz>           q_OS, Hamilton (w, x, y, z)
//   end                                          the sender is done: the stream ends
// One sample per line ('\n', a trailing '\r' is ignored); empty lines and lines starting with
// '#' are skipped. t_ns is the sender's time [ns], an integer. A line that does not parse,
// has a non-finite value, an inertial reading beyond the plausible ranges, or a quaternion
// whose norm is off by more than the tolerance is counted, logged (escaped) with its line
// number and dropped, never passed on.
//
// Transports: UDP (udp://HOST:PORT: bind HOST:PORT and receive; one or more whole lines per
// datagram) and a serial device (a tty path, opened read-only in raw mode via termios).

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "core/samples.h"
#include "core/sensor_ranges.h"
#include "tools/common/inertial_line.h"
#include "tools/teleop/live_source.h"

namespace mimic::tools {

struct InertialLineOptions {
  std::string source;  // udp://HOST:PORT or a serial device path (/dev/ttyUSB0)
  // kArrival: SteadyNow at arrival − latency_s. kSender: t_ns as sent.
  LiveTimestamps timestamps = LiveTimestamps::kArrival;
  double latency_s = 0.0;  // sensor to arrival [s] (kArrival)
  double quaternion_norm_tolerance = 0.01;
  core::SensorRanges ranges;  // an inertial reading beyond them is dropped and counted
  int serial_baud = 115200;  // serial only: one of the standard termios rates
  int udp_receive_buffer_bytes = 1 << 20;  // SO_RCVBUF asked for
  int max_line_bytes = 1024;  // longer lines are malformed
  // The stream ends after this long without data once data has come (0: only on "end") [s].
  double end_after_idle_s = 0.0;
  int log_first_malformed = 20;  // log each of the first N malformed lines, then every 100th
  double poll_period_s = 0.05;   // how often a blocked read looks at the stop flag [s]
};
// Throws core::Error naming the option ("imu.NAME: ...") or the source.
void Validate(const InertialLineOptions& options);

class InertialLineProducer final : public LiveProducer {
 public:
  // Binds the socket or opens and configures the tty. Throws core::Error naming the source
  // (address in use, no such device, not a terminal, unsupported baud rate).
  explicit InertialLineProducer(const InertialLineOptions& options);
  ~InertialLineProducer() override;

  std::string name() const override { return "imu " + options_.source; }
  LiveTimestamps timestamps() const override { return options_.timestamps; }
  core::Timestamp_ns latency_ns() const override { return latency_ns_; }
  bool is_camera() const override { return false; }
  bool block_when_full() const override { return false; }
  void Run(SampleSink* sink) override;

  // UDP: the port bound (useful with port 0); 0 for serial.
  int bound_port() const { return bound_port_; }
  std::int64_t lines() const { return line_number_; }

 private:
  // Binds the UDP socket, or opens the tty in raw mode; throw core::Error naming the source.
  void OpenUdp(const std::string& host, int port);
  void OpenSerial();
  // Parses and pushes one line; false when it was "end" or the sink is stopping.
  bool HandleLine(std::string_view line, core::Timestamp_ns arrival_ns, SampleSink* sink);
  void RunUdp(SampleSink* sink);
  void RunSerial(SampleSink* sink);
  // Waits up to one poll period for input on fd_: kReady, kIdle (nothing yet), or kEnd (idle
  // for end_after_idle_s since `last_data_ns`, or a poll error, pushed to the sink).
  enum class PollOutcome { kReady, kIdle, kEnd };
  PollOutcome PollInput(core::Timestamp_ns last_data_ns, SampleSink* sink) const;

  InertialLineOptions options_;
  core::Timestamp_ns latency_ns_ = 0;
  bool udp_ = false;
  int fd_ = -1;
  int bound_port_ = 0;
  std::int64_t line_number_ = 0;
  std::int64_t malformed_ = 0;
};

}  // namespace mimic::tools
