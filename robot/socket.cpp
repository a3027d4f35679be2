#include "robot/socket.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <glog/logging.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <memory>

namespace mimic::robot {

namespace {

constexpr int kListenBacklog = 4;
// The send buffer is compacted once this much of its front has been written.
constexpr std::size_t kCompactBytes = 16384;

bool MakeStream(int fd, std::string* error) {
  const int flags = ::fcntl(fd, F_GETFL, 0);
  if (flags < 0 || ::fcntl(fd, F_SETFL, flags | O_NONBLOCK) < 0) {
    *error = "fcntl(O_NONBLOCK): " + ErrnoText(errno);
    return false;
  }
  // Commands are small and latency matters more than packet count.
  const int one = 1;
  if (::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one)) < 0) {
    *error = "setsockopt(TCP_NODELAY): " + ErrnoText(errno);
    return false;
  }
  return true;
}

struct AddrInfoDeleter {
  void operator()(addrinfo* info) const { ::freeaddrinfo(info); }
};
using AddrInfoPtr = std::unique_ptr<addrinfo, AddrInfoDeleter>;

AddrInfoPtr Resolve(const RobotAddress& address, bool passive, std::string* error) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_NUMERICSERV | (passive ? AI_PASSIVE : 0);
  addrinfo* result = nullptr;
  const std::string port = std::to_string(address.port);
  const int rc = ::getaddrinfo(address.host.c_str(), port.c_str(), &hints, &result);
  if (rc != 0) {
    *error = "cannot resolve '" + address.host + "': " + ::gai_strerror(rc);
    return nullptr;
  }
  return AddrInfoPtr(result);
}

std::string PeerText(const sockaddr_storage& addr) {
  char host[NI_MAXHOST] = "";
  char port[NI_MAXSERV] = "";
  ::getnameinfo(reinterpret_cast<const sockaddr*>(&addr), sizeof(addr), host, sizeof(host), port,
                sizeof(port), NI_NUMERICHOST | NI_NUMERICSERV);
  return std::string(host) + ":" + port;
}

}  // namespace

std::string ErrnoText(int error_number) { return std::strerror(error_number); }

UniqueFd& UniqueFd::operator=(UniqueFd&& other) noexcept {
  if (this != &other) Reset(other.Release());
  return *this;
}

int UniqueFd::Release() {
  const int fd = fd_;
  fd_ = -1;
  return fd;
}

void UniqueFd::Reset(int fd) {
  if (fd_ >= 0) ::close(fd_);
  fd_ = fd;
}

WakeEvent::WakeEvent() : fd_(::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)) {
  PCHECK(fd_.valid()) << "eventfd";
}

void WakeEvent::Notify() {
  const std::uint64_t one = 1;
  // A full counter (EAGAIN) already means "wake up"; nothing else can fail here.
  [[maybe_unused]] const ssize_t n = ::write(fd_.get(), &one, sizeof(one));
}

void WakeEvent::Drain() {
  std::uint64_t count = 0;
  [[maybe_unused]] const ssize_t n = ::read(fd_.get(), &count, sizeof(count));
}

UniqueFd ConnectNonBlocking(const RobotAddress& address, bool* in_progress, std::string* error) {
  *in_progress = false;
  const AddrInfoPtr info = Resolve(address, /*passive=*/false, error);
  if (!info) return UniqueFd();
  // The first address only: a robot has one, and trying several would stretch the timeout.
  const addrinfo* a = info.get();
  UniqueFd fd(::socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC, a->ai_protocol));
  if (!fd.valid()) {
    *error = "socket: " + ErrnoText(errno);
    return UniqueFd();
  }
  if (!MakeStream(fd.get(), error)) return UniqueFd();
  if (::connect(fd.get(), a->ai_addr, a->ai_addrlen) == 0) return fd;
  if (errno == EINPROGRESS) {
    *in_progress = true;
    return fd;
  }
  *error = "connect to " + FormatRobotAddress(address) + ": " + ErrnoText(errno);
  return UniqueFd();
}

std::string ConnectResult(int fd) {
  int so_error = 0;
  socklen_t length = sizeof(so_error);
  if (::getsockopt(fd, SOL_SOCKET, SO_ERROR, &so_error, &length) < 0) return ErrnoText(errno);
  return so_error == 0 ? std::string() : ErrnoText(so_error);
}

UniqueFd ListenTcp(const RobotAddress& address, std::string* error) {
  const AddrInfoPtr info = Resolve(address, /*passive=*/true, error);
  if (!info) return UniqueFd();
  const addrinfo* a = info.get();
  UniqueFd fd(::socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC, a->ai_protocol));
  if (!fd.valid()) {
    *error = "socket: " + ErrnoText(errno);
    return UniqueFd();
  }
  const int one = 1;
  if (::setsockopt(fd.get(), SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one)) < 0) {
    *error = "setsockopt(SO_REUSEADDR): " + ErrnoText(errno);
    return UniqueFd();
  }
  if (::bind(fd.get(), a->ai_addr, a->ai_addrlen) < 0) {
    *error = "bind " + FormatRobotAddress(address) + ": " + ErrnoText(errno);
    return UniqueFd();
  }
  if (::listen(fd.get(), kListenBacklog) < 0) {
    *error = "listen: " + ErrnoText(errno);
    return UniqueFd();
  }
  const int flags = ::fcntl(fd.get(), F_GETFL, 0);
  if (flags < 0 || ::fcntl(fd.get(), F_SETFL, flags | O_NONBLOCK) < 0) {
    *error = "fcntl(O_NONBLOCK): " + ErrnoText(errno);
    return UniqueFd();
  }
  return fd;
}

int LocalPort(int fd) {
  sockaddr_storage addr{};
  socklen_t length = sizeof(addr);
  if (::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &length) < 0) return -1;
  if (addr.ss_family == AF_INET) return ntohs(reinterpret_cast<sockaddr_in*>(&addr)->sin_port);
  if (addr.ss_family == AF_INET6) return ntohs(reinterpret_cast<sockaddr_in6*>(&addr)->sin6_port);
  return -1;
}

UniqueFd AcceptStream(int listen_fd, std::string* peer, std::string* error) {
  sockaddr_storage addr{};
  socklen_t length = sizeof(addr);
  UniqueFd fd(::accept4(listen_fd, reinterpret_cast<sockaddr*>(&addr), &length, SOCK_CLOEXEC));
  if (!fd.valid()) {
    if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)
      *error = "accept: " + ErrnoText(errno);
    return UniqueFd();
  }
  if (!MakeStream(fd.get(), error)) return UniqueFd();
  *peer = PeerText(addr);
  return fd;
}

void SendBuffer::Append(std::string_view bytes) {
  data_.append(bytes);
  appended_total_ += bytes.size();
}

bool SendBuffer::Flush(int fd, std::string* error) {
  while (pending() > 0) {
    // MSG_NOSIGNAL: a peer that went away must be an error here, not a SIGPIPE that kills us.
    const ssize_t n = ::send(fd, data_.data() + offset_, pending(), MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n < 0) {
      if (errno == EINTR) continue;
      if (errno == EAGAIN || errno == EWOULDBLOCK) break;
      *error = "send: " + ErrnoText(errno);
      return false;
    }
    offset_ += static_cast<std::size_t>(n);
    written_total_ += static_cast<std::uint64_t>(n);
  }
  if (offset_ == data_.size()) {
    data_.clear();
    offset_ = 0;
  } else if (offset_ >= kCompactBytes) {
    data_.erase(0, offset_);
    offset_ = 0;
  }
  return true;
}

void SendBuffer::Clear() {
  written_total_ += pending();  // what was queued will never be written; keep totals aligned
  data_.clear();
  offset_ = 0;
}

}  // namespace mimic::robot
