#include "call.hpp"

#include <spdlog/spdlog.h>

#include "vfreg/fixture/model_store.hpp"
#include "vfreg/registration/errors.hpp"
#include "vfreg/wire/convert.hpp"

namespace vfreg::service {
namespace {

// Compares without leaking the position of the first difference through timing.
bool same(const std::string& a, std::string_view b) {
  if (a.size() != b.size()) return false;
  unsigned char d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d |= static_cast<unsigned char>(a[i] ^ b[i]);
  return d == 0;
}

}  // namespace

Call::Call(grpc::ServerContext* context, const char* method, const Security& security,
           std::size_t request_bytes)
    : context_(context),
      method_(method),
      security_(security),
      bytes_in_(request_bytes),
      start_(std::chrono::steady_clock::now()) {}

grpc::Status Call::authorize() const {
  if (security_.token.empty()) return grpc::Status::OK;
  const auto& md = context_->client_metadata();
  const auto it = md.find("authorization");
  if (it == md.end())
    return {grpc::StatusCode::UNAUTHENTICATED, "this server needs a bearer token"};
  const std::string_view value(it->second.data(), it->second.size());
  constexpr std::string_view prefix = "Bearer ";
  if (value.substr(0, prefix.size()) != prefix ||
      !same(security_.token, value.substr(prefix.size())))
    return {grpc::StatusCode::UNAUTHENTICATED, "bearer token rejected"};
  return grpc::Status::OK;
}

grpc::Status Call::finish(const grpc::Status& status) {
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const auto level = status.ok() ? spdlog::level::info : spdlog::level::warn;
  spdlog::log(level, "{} peer={} in={}B out={}B {:.3f}s {}{}{}", method_, context_->peer(),
              bytes_in_, bytes_out_, s, static_cast<int>(status.error_code()),
              status.ok() ? "" : " ", status.error_message());
  return status;
}

grpc::Status status_of(std::exception_ptr error) {
  using grpc::StatusCode;
  try {
    std::rethrow_exception(error);
  } catch (const wire::WireError& e) {
    return {StatusCode::INVALID_ARGUMENT, e.what()};
  } catch (const fixture::StoreError& e) {
    switch (e.kind()) {
      case fixture::StoreError::Kind::not_found:
        return {StatusCode::NOT_FOUND, e.what()};
      case fixture::StoreError::Kind::exists:
        return {StatusCode::ALREADY_EXISTS, e.what()};
      case fixture::StoreError::Kind::invalid_name:
        return {StatusCode::INVALID_ARGUMENT, e.what()};
      case fixture::StoreError::Kind::corrupt:
        return {StatusCode::DATA_LOSS, e.what()};
      case fixture::StoreError::Kind::io:
        return {StatusCode::INTERNAL, e.what()};
      case fixture::StoreError::Kind::unavailable:
        return {StatusCode::UNAVAILABLE, e.what()};
    }
  } catch (const registration::RegistrationError& e) {
    return {e.kind() == registration::RegistrationError::Kind::invalid_input
                ? StatusCode::INVALID_ARGUMENT
                : StatusCode::ABORTED,
            std::string("registration failed: ") + e.what()};
  } catch (const std::invalid_argument& e) {
    return {StatusCode::INVALID_ARGUMENT, e.what()};
  } catch (const std::bad_alloc&) {
    return {StatusCode::RESOURCE_EXHAUSTED, "out of memory"};
  } catch (const std::exception& e) {
    return {StatusCode::INTERNAL, e.what()};
  } catch (...) {
  }
  return {StatusCode::INTERNAL, "unknown error"};
}

}  // namespace vfreg::service
