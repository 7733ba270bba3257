#pragma once
// The connection every vfreg client shares: options, the error type, a channel with the
// keep-alive and message limits the server expects, and the call patterns (a unary call retried
// on UNAVAILABLE when idempotent; a server-streaming job). Needs gRPC and the generated stubs
// only: the robot's thin link and the full client both build on it.

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>

namespace vfreg::client {

struct ClientOptions {
  // HOST:PORT, or several replicas: A:P1,B:P2 (IP literals), dns:///NAME:PORT, ipv4:A:P1,B:P2.
  std::string target = "127.0.0.1:50051";
  std::string token;                       // bearer token, sent with every call
  std::string tls_ca;                      // CA file (PEM): use TLS and check the server against it
  std::string tls_cert;                    // client certificate (PEM) for mutual TLS
  std::string tls_key;                     // its key
  std::string tls_server_name;   // override of the name checked in the server's certificate
  double call_timeout_s = 30.0;  // unary calls
  double job_timeout_s = 0.0;    // Register, CreateModel, UpdateFixture; 0: no deadline
  int retries = 3;               // extra attempts on UNAVAILABLE (idempotent calls)
  double retry_backoff_s = 0.2;  // first pause; doubles each time
  int max_message_mb = 256;
};

class ClientError : public std::runtime_error {
 public:
  ClientError(grpc::StatusCode code, const std::string& what)
      : std::runtime_error(what), code_(code) {}
  grpc::StatusCode code() const { return code_; }

 private:
  grpc::StatusCode code_;
};

// gRPC's target for --server: a comma list of IP:PORT becomes an ipv4:/ipv6: list; a gRPC URI
// (dns:///…, ipv4:…, unix:…) or one HOST:PORT passes as it is. ClientError(INVALID_ARGUMENT) for a
// list with a host name in it (gRPC cannot resolve one; dns:/// is the way).
std::string grpc_target(const std::string& server);

[[noreturn]] void fail(const grpc::Status& s, const char* call);

class Channel {
 public:
  // Throws ClientError(INVALID_ARGUMENT) if a TLS file cannot be read. Connects lazily.
  explicit Channel(ClientOptions options);

  const std::shared_ptr<grpc::Channel>& get() const { return channel_; }
  const ClientOptions& options() const { return o_; }

  // Deadline (none for timeout_s ≤ 0) and the bearer token.
  void prepare(grpc::ClientContext& c, double timeout_s) const;

  // A unary call, retried on UNAVAILABLE when `idempotent`.
  template <class Call>
  void unary(const char* name, bool idempotent, Call&& call) const {
    double pause = o_.retry_backoff_s;
    for (int attempt = 0;; ++attempt) {
      grpc::ClientContext c;
      prepare(c, o_.call_timeout_s);
      const grpc::Status s = call(c);
      if (s.ok()) return;
      if (!idempotent || s.error_code() != grpc::StatusCode::UNAVAILABLE || attempt >= o_.retries)
        fail(s, name);
      std::this_thread::sleep_for(std::chrono::duration<double>(pause));
      pause *= 2.0;
    }
  }

  // A server-streaming job: each event to `on_event` (false cancels the job). Retried on
  // UNAVAILABLE only if nothing had arrived.
  template <class Event, class Start, class OnEvent>
  void job(const char* name, bool idempotent, Start&& start, OnEvent&& on_event) const {
    double pause = o_.retry_backoff_s;
    for (int attempt = 0;; ++attempt) {
      grpc::ClientContext c;
      prepare(c, o_.job_timeout_s);
      auto reader = start(c);
      Event e;
      bool any = false, cancelled = false;
      while (reader->Read(&e)) {
        any = true;
        if (!cancelled && !on_event(e)) {
          c.TryCancel();
          cancelled = true;
        }
      }
      const grpc::Status s = reader->Finish();
      if (s.ok()) return;
      if (cancelled)
        throw ClientError(grpc::StatusCode::CANCELLED, std::string(name) + ": cancelled");
      if (!idempotent || any || s.error_code() != grpc::StatusCode::UNAVAILABLE ||
          attempt >= o_.retries)
        fail(s, name);
      std::this_thread::sleep_for(std::chrono::duration<double>(pause));
      pause *= 2.0;
    }
  }

 private:
  ClientOptions o_;
  std::shared_ptr<grpc::Channel> channel_;
};

}  // namespace vfreg::client
