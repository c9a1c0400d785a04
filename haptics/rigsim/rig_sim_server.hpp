// `telenano rig-sim`: a Nanonis-protocol server (../shared/rig/
// nanonis-tcp-protocol.txt) backed by the virtual AFM (virtual_afm.hpp), for
// training, demos and tests: any Nanonis client, in any language, works
// against it. It listens on one port (127.0.0.1 unless told otherwise) and
// serves several clients at once, each connection's requests one after the
// other (as the document says). Every function it implements is answered
// exactly as the document specifies (haptics/nanonis/functions.hpp); any
// other gets the protocol's error: an error status of 1 and a description.
// A request whose arguments do not fit its function is answered with an
// error too; a header that breaks the format closes the connection.
//
// For testing clients it can misbehave on purpose (RigSimFault): reply with
// garbage, late, to the wrong command (out of order), with a broken body, a
// NaN, an error status, or drop the connection, from a given request on.
#pragma once

#include <atomic>
#include <cstdint>
#include <list>
#include <mutex>
#include <string>
#include <thread>

#include "haptics/nanonis/tcp.hpp"
#include "haptics/rigsim/virtual_afm.hpp"

namespace telenano::rigsim {

enum class FaultKind { none, garbage, late, drop, out_of_order, malformed, nan, error };
// "none|garbage|late|drop|out-of-order|malformed|nan|error".
const char* fault_kind_names();
FaultKind parse_fault_kind(const std::string& name);  // telenano::InputError for another

struct RigSimFault {
  FaultKind kind = FaultKind::none;
  std::uint64_t after_requests = 0;  // requests served normally first (over all clients)
  double delay_s = 0.5;              // late: this long before each reply
};

struct RigSimOptions {
  std::string bind = "127.0.0.1";
  int port = 0;                      // 0: the system picks one
  RigSimFault fault;
  int max_clients = 8;
};

class RigSimServer {
 public:
  // Binds and listens (nanonis::LinkError when it cannot).
  RigSimServer(VirtualAfm& afm, const RigSimOptions& options);
  ~RigSimServer();
  int port() const { return listener_.port(); }

  // Serve until `stop` turns true (the accept loop in this thread); then
  // close every connection and return.
  void run(const std::atomic<bool>& stop);
  // The same on a thread of its own (tests): start(), then stop().
  void start();
  void stop();

  std::uint64_t requests() const { return requests_.load(); }
  std::uint64_t connections() const { return connections_.load(); }

  // One request's response (no I/O): the function's return arguments and
  // error section, or the protocol's error for an unknown function.
  std::vector<std::uint8_t> respond(const std::string& command, const std::vector<std::uint8_t>& body);

 private:
  struct Connection {
    nanonis::TcpStream stream;
    std::thread thread;
    std::atomic<bool> done{false};
  };
  void serve(Connection& c);
  void reap(bool all);

  VirtualAfm& afm_;
  RigSimOptions options_;
  nanonis::TcpListener listener_;
  std::mutex connections_mutex_;
  std::list<Connection> connections_list_;
  std::atomic<std::uint64_t> requests_{0}, connections_{0};
  std::atomic<bool> stopping_{false}, own_stop_{false};
  std::thread own_thread_;
  // OsciHR settings (per server, as the controller's module is one).
  std::mutex osci_mutex_;
  int osci_channel_ = 0, osci_oversampling_ = 0, osci_samples_ = 1024;
};

}  // namespace telenano::rigsim
