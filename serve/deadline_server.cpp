#include "serve/deadline_server.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <string>

namespace teamtune::serve {
namespace {

using Clock = std::chrono::steady_clock;

int milliseconds_of(time_t seconds, time_t microseconds) {
  return static_cast<int>(seconds * 1000 + microseconds / 1000);
}

// "ip", port of a socket address (IPv4 or IPv6), as httplib's own stream gives them
void address_of(const sockaddr_storage& address, std::string& ip, int& port) {
  std::array<char, INET6_ADDRSTRLEN> text{};
  if (address.ss_family == AF_INET) {
    const auto& v4 = reinterpret_cast<const sockaddr_in&>(address);
    ::inet_ntop(AF_INET, &v4.sin_addr, text.data(), text.size());
    port = ntohs(v4.sin_port);
  } else if (address.ss_family == AF_INET6) {
    const auto& v6 = reinterpret_cast<const sockaddr_in6&>(address);
    ::inet_ntop(AF_INET6, &v6.sin6_addr, text.data(), text.size());
    port = ntohs(v6.sin6_port);
  }
  ip = text.data();
}

// A connection's socket as httplib::Stream: reads (buffered, since the library's line
// reader asks for one byte at a time) wait at most the read timeout and never past the
// request's deadline; writes wait at most the write timeout.
class DeadlineStream : public httplib::Stream {
 public:
  DeadlineStream(socket_t sock, Clock::time_point deadline, int read_timeout_ms, int write_timeout_ms)
      : sock_(sock), deadline_(deadline), read_timeout_ms_(read_timeout_ms), write_timeout_ms_(write_timeout_ms) {}

  bool is_readable() const override { return buffered() > 0 || wait(POLLIN, read_wait_ms()); }
  bool is_writable() const override { return wait(POLLOUT, write_timeout_ms_); }

  ssize_t read(char* ptr, size_t size) override {
    if (buffered() == 0) {
      if (!wait(POLLIN, read_wait_ms())) return -1;
      const ssize_t received = ::recv(sock_, buffer_.data(), buffer_.size(), 0);
      if (received <= 0) return received;
      begin_ = 0;
      end_ = static_cast<std::size_t>(received);
    }
    const std::size_t count = std::min(size, buffered());
    std::memcpy(ptr, buffer_.data() + begin_, count);
    begin_ += count;
    return static_cast<ssize_t>(count);
  }

  ssize_t write(const char* ptr, size_t size) override {
    if (!is_writable()) return -1;
    return ::send(sock_, ptr, size, MSG_NOSIGNAL);
  }

  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    sockaddr_storage address{};
    socklen_t length = sizeof address;
    if (::getpeername(sock_, reinterpret_cast<sockaddr*>(&address), &length) == 0) address_of(address, ip, port);
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    sockaddr_storage address{};
    socklen_t length = sizeof address;
    if (::getsockname(sock_, reinterpret_cast<sockaddr*>(&address), &length) == 0) address_of(address, ip, port);
  }
  socket_t socket() const override { return sock_; }

  // Whether the first byte of the request comes before its deadline.
  bool first_byte_arrives() const { return wait(POLLIN, read_wait_ms()); }

 private:
  std::size_t buffered() const { return end_ - begin_; }

  // the read timeout, cut short by the deadline (0 once it has passed)
  int read_wait_ms() const {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline_ - Clock::now()).count();
    return static_cast<int>(std::clamp<long long>(left, 0, read_timeout_ms_));
  }

  bool wait(short events, int timeout_ms) const {
    if (timeout_ms <= 0) return false;
    pollfd descriptor{sock_, events, 0};
    int ready = 0;
    do {
      ready = ::poll(&descriptor, 1, timeout_ms);
    } while (ready < 0 && errno == EINTR);
    return ready > 0 && (descriptor.revents & (events | POLLHUP | POLLERR)) != 0;
  }

  socket_t sock_;
  Clock::time_point deadline_;
  int read_timeout_ms_;
  int write_timeout_ms_;
  std::array<char, 4096> buffer_{};
  std::size_t begin_ = 0;
  std::size_t end_ = 0;
};

}  // namespace

bool DeadlineServer::process_and_close_socket(socket_t sock) {
  DeadlineStream stream(sock, Clock::now() + request_time_, milliseconds_of(read_timeout_sec_, read_timeout_usec_),
                        milliseconds_of(write_timeout_sec_, write_timeout_usec_));
  bool answered = false;
  if (stream.first_byte_arrives()) {
    bool connection_closed = false;
    // one request per connection (the close), as set_keep_alive_max_count(1) asked of the library
    answered = process_request(stream, true, connection_closed, nullptr);
  }
  ::shutdown(sock, SHUT_RDWR);
  ::close(sock);
  return answered;
}

}  // namespace teamtune::serve
