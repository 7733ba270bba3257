#pragma once
// What every RPC handler does around its work: check the bearer token, map exceptions to status
// codes, and log one line (method, peer, bytes in and out, duration, status).

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <exception>
#include <string>

namespace vfreg::service {

struct Security {
  std::string token;  // empty: no token required
};

class Call {
 public:
  Call(grpc::ServerContext* context, const char* method, const Security& security,
       std::size_t request_bytes);
  // OK, or UNAUTHENTICATED when a token is configured and the call lacks it.
  grpc::Status authorize() const;
  void sent(std::size_t bytes) { bytes_out_ += bytes; }
  // Logs the call and returns `status`.
  grpc::Status finish(const grpc::Status& status);

 private:
  grpc::ServerContext* context_;
  const char* method_;
  const Security& security_;
  std::size_t bytes_in_, bytes_out_ = 0;
  std::chrono::steady_clock::time_point start_;
};

// The status for an exception from validation or work: WireError and bad input → INVALID_ARGUMENT,
// StoreError by kind (NOT_FOUND, ALREADY_EXISTS, DATA_LOSS, ...), a numerical registration
// failure → ABORTED, anything else → INTERNAL.
grpc::Status status_of(std::exception_ptr error);

}  // namespace vfreg::service
