// teamtune serve's HTTP server: cpp-httplib's, with a bound on the time a request may take
// to arrive. cpp-httplib (0.11) bounds each read of a request (its read timeout) but not
// their sum, so a client that sends its headers a byte at a time, each within the read
// timeout, held a thread for as long as it liked: eight such clients held every thread
// of the default --threads and the dashboard answered no one else (docs/RELIABILITY.md,
// case 20). The connection handling written here is what the library lacks: each
// connection is read through a stream whose reads end at the request's deadline, and then
// handed to the library's own request processing.
//
// Include it last: <httplib.h> brings <resolv.h>, whose _res macro would rename a
// parameter of Eigen's.
#pragma once

#include <chrono>

#include <httplib.h>

namespace teamtune::serve {

class DeadlineServer : public httplib::Server {
 public:
  // A request must arrive whole (request line, headers, any body) within `request_time`
  // of its connection being taken up, or the connection is closed; every read also keeps
  // the library's read timeout, every write its write timeout. One request per connection.
  explicit DeadlineServer(std::chrono::milliseconds request_time) : request_time_(request_time) {}

 private:
  // the library's per-connection entry point (a virtual member it calls for each
  // accepted socket)
  bool process_and_close_socket(socket_t sock) override;

  std::chrono::milliseconds request_time_;
};

}  // namespace teamtune::serve
