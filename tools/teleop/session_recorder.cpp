#include "tools/teleop/session_recorder.h"

#include <glog/logging.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <algorithm>
#include <filesystem>
#include <utility>

#include "core/dataset_layout.h"
#include "core/dataset_writer.h"
#include "core/error.h"
#include "core/text_table.h"
#include "robot/clock.h"
#include "tools/teleop/recording_files.h"

namespace mimic::tools::teleop {

namespace {

namespace fs = std::filesystem;

// An existing --record folder is replaced only when it is empty or an earlier recording.
void CheckReplaceable(const std::string& dir, const std::string& flag) {
  const fs::path target(dir);
  std::error_code ec;
  if (!fs::exists(target, ec)) return;
  if (!fs::is_directory(target, ec)) throw core::Error(flag + ": exists and is not a folder; not replaced");
  if (fs::is_empty(target, ec) || fs::exists(target / kRecordingJson, ec)) return;
  throw core::Error(flag + ": exists and is neither empty nor a recording (no " + kRecordingJson +
                    "); not replaced");
}

StagedOutputFolder MakeStaging(const std::string& dir, const std::string& flag) {
  CheckReplaceable(dir, flag);
  try {
    return StagedOutputFolder(dir, "recording");
  } catch (const core::Error& e) {
    throw core::Error(flag + ": " + e.what());
  }
}

// A table of `rows` under `header`, one line each by `write_row`, written atomically.
template <typename Row, typename WriteRow>
void WriteRows(const std::string& path, const char* header, const std::vector<Row>& rows, const WriteRow& write_row) {
  core::AtomicFileWriter writer(path);
  writer.stream() << header << "\n";
  for (const Row& r : rows) {
    write_row(writer.stream(), r);
    writer.stream() << "\n";
  }
  writer.Commit();
}

void WriteArrivalCsv(const std::string& path, const std::vector<RecordedArrival>& rows) {
  WriteRows(path, kArrivalHeader, rows, [](std::ostream& out, const RecordedArrival& r) {
    out << r.t_ns << "," << r.arrival_ns << "," << r.sequence;
  });
}

void WriteSendCsv(const std::string& path, const std::vector<SendRecord>& rows) {
  WriteRows(path, kSendHeader, rows, [](std::ostream& out, const SendRecord& r) {
    out << r.frame_t_ns << "," << r.horizon_ns << "," << r.ahead_samples;
  });
}

}  // namespace

SessionRecorder::SessionRecorder(const std::string& dir, const std::string& flag, RecordingSetup setup,
                                 const RecorderOptions& options)
    : flag_(flag), setup_(std::move(setup)), options_(options), staging_(MakeStaging(dir, flag)) {
  CHECK_GE(options_.queue_capacity, 1);
  std::error_code ec;
  fs::copy_file(setup_.config_file, staging_.path() / kRecordedConfig, ec);
  if (ec) throw core::Error(flag_ + ": cannot copy the config " + setup_.config_file + ": " + ec.message());
  try {
    writer_ = std::make_unique<core::DatasetWriter>(staging_.path().string());
  } catch (const core::Error& e) {
    throw core::Error(flag_ + ": " + e.what());
  }
  writer_->SetCameraCalibration(setup_.camera);
  writer_->SetInertialCalibration(setup_.inertial);
  if (setup_.orientation) writer_->SetOrientationCalibration(*setup_.orientation);
  thread_ = std::thread([this] { RunWriter(); });
}

SessionRecorder::~SessionRecorder() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
  }
  ready_.notify_all();
  if (thread_.joinable()) thread_.join();
  // staging_'s destructor removes an unpublished recording.
}

void SessionRecorder::Push(Message message) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (closing_) return;
    if (static_cast<int>(queue_.size()) >= options_.queue_capacity) {
      ++(message.sample ? stats_.dropped_full : stats_.sends_dropped_full);
      return;
    }
    queue_.push_back(std::move(message));
    stats_.max_queued = std::max<std::int64_t>(stats_.max_queued, static_cast<std::int64_t>(queue_.size()));
  }
  ready_.notify_one();
}

void SessionRecorder::OnSample(const core::SensorSample& sample, core::Timestamp_ns arrival_ns) {
  Message message;
  message.arrival_ns = arrival_ns;
  message.sequence = next_sequence_++;  // the loop's thread only
  if (const auto* frame = std::get_if<core::CameraFrame>(&sample)) {
    // The image is copied: the writer encodes it later, and nothing may change it meanwhile.
    core::CameraFrame copy;
    copy.t_ns = frame->t_ns;
    copy.image = frame->image.clone();
    message.sample = std::move(copy);
  } else {
    message.sample = sample;
  }
  Push(std::move(message));
}

void SessionRecorder::OnSend(const SendRecord& send) {
  Message message;
  message.send = send;
  Push(std::move(message));
}

namespace {

// The calling thread's niceness raised by `increment` (Linux: setpriority on a thread id
// applies to that thread alone). Raising it needs no privilege; a failure only costs priority.
void LowerThisThreadsPriority(int increment) {
  if (increment <= 0) return;
  const id_t tid = static_cast<id_t>(::syscall(SYS_gettid));
  errno = 0;
  const int nice_now = ::getpriority(PRIO_PROCESS, tid);
  if (errno == 0 && ::setpriority(PRIO_PROCESS, tid, nice_now + increment) == 0) return;
  LOG(WARNING) << "recorder: cannot lower the writer thread's priority: " << std::strerror(errno);
}

}  // namespace

void SessionRecorder::RunWriter() {
  LowerThisThreadsPriority(options_.writer_nice_increment);
  while (true) {
    Message message;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      ready_.wait(lock, [this] { return closing_ || !queue_.empty(); });
      if (queue_.empty()) return;  // closing, and everything written
      message = std::move(queue_.front());
      queue_.pop_front();
    }
    if (error_.empty()) Write(message);
  }
}

// One message into the dataset; the first error stops the recording (Finish reports it).
void SessionRecorder::Write(const Message& message) {
  try {
    if (!message.sample) {
      sends_.push_back(message.send);
      return;
    }
    const core::SensorSample& sample = *message.sample;
    const RecordedArrival row{core::TimestampOf(sample), message.arrival_ns, message.sequence};
    if (const auto* frame = std::get_if<core::CameraFrame>(&sample)) {
      writer_->AddCameraFrame(frame->t_ns, frame->image);
      camera_rows_.push_back(row);
      ++stats_.frames;
    } else if (const auto* imu = std::get_if<core::InertialSample>(&sample)) {
      writer_->AddInertial(*imu);
      inertial_rows_.push_back(row);
    } else {
      if (!setup_.orientation) throw core::Error("an orientation sample in a run that reads none");
      writer_->AddOrientation(std::get<core::OrientationSample>(sample));
      orientation_rows_.push_back(row);
    }
    ++stats_.samples;
  } catch (const core::Error& e) {
    error_ = e.what();
    LOG(ERROR) << flag_ << ": recording stopped: " << error_;
  }
}

void SessionRecorder::WriteTables() {
  writer_->Finish();
  const core::DatasetLayout layout(staging_.path().string());
  WriteArrivalCsv((fs::path(layout.CameraDir()) / kArrivalCsv).string(), camera_rows_);
  WriteArrivalCsv((fs::path(layout.InertialDir()) / kArrivalCsv).string(), inertial_rows_);
  if (setup_.orientation) {
    WriteArrivalCsv((fs::path(layout.OrientationDir()) / kArrivalCsv).string(), orientation_rows_);
  }
  WriteSendCsv((fs::path(layout.CameraDir()) / kSendCsv).string(), sends_);
  Json document = setup_.run;
  document["samples_recorded"] = stats_.samples;
  document["frames_recorded"] = stats_.frames;
  document["samples_dropped_queue_full"] = stats_.dropped_full;
  document["send_plans_dropped_queue_full"] = stats_.sends_dropped_full;
  document["queue_max"] = stats_.max_queued;
  document["queue_capacity"] = options_.queue_capacity;
  WriteJsonFile((staging_.path() / kRecordingJson).string(), document);
}

RecorderStats SessionRecorder::Finish() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
  }
  ready_.notify_all();
  if (thread_.joinable()) thread_.join();
  if (!error_.empty()) throw core::Error(flag_ + ": " + error_ + " (nothing recorded)");
  try {
    WriteTables();
    staging_.Publish();
  } catch (const core::Error& e) {
    throw core::Error(flag_ + ": " + e.what() + " (nothing recorded)");
  }
  LOG(INFO) << flag_ << ": " << stats_.frames << " frames, " << stats_.samples << " samples recorded ("
            << stats_.dropped_full << " left out: queue full)";
  return stats_;
}

bool RecordingSource::Next(core::SensorSample* out) {
  if (!inner_->Next(out)) return false;
  recorder_->OnSample(*out, robot::SteadyNow_ns());
  return true;
}

}  // namespace mimic::tools::teleop
