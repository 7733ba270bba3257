#include "vfreg/client/channel.hpp"

#include <fstream>
#include <sstream>

namespace vfreg::client {
namespace {

std::string slurp(const std::string& path, const char* what) {
  std::ifstream in(path);
  if (!in)
    throw ClientError(grpc::StatusCode::INVALID_ARGUMENT,
                      std::string(what) + ": " + path + ": cannot read");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

void fail(const grpc::Status& s, const char* call) {
  throw ClientError(s.error_code(), std::string(call) + ": " + s.error_message());
}

Channel::Channel(ClientOptions options) : o_(std::move(options)) {
  std::shared_ptr<grpc::ChannelCredentials> creds;
  if (!o_.tls_ca.empty() || !o_.tls_cert.empty()) {
    grpc::SslCredentialsOptions ssl;
    if (!o_.tls_ca.empty()) ssl.pem_root_certs = slurp(o_.tls_ca, "--tls-ca");
    if (!o_.tls_cert.empty()) ssl.pem_cert_chain = slurp(o_.tls_cert, "--tls-cert");
    if (!o_.tls_key.empty()) ssl.pem_private_key = slurp(o_.tls_key, "--tls-key");
    creds = grpc::SslCredentials(ssl);
  } else {
    creds = grpc::InsecureChannelCredentials();
  }
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(o_.max_message_mb * 1024 * 1024);
  args.SetMaxSendMessageSize(o_.max_message_mb * 1024 * 1024);
  args.SetInt(GRPC_ARG_KEEPALIVE_TIME_MS, 60'000);
  args.SetInt(GRPC_ARG_KEEPALIVE_TIMEOUT_MS, 20'000);
  args.SetInt(GRPC_ARG_KEEPALIVE_PERMIT_WITHOUT_CALLS, 1);
  args.SetInt(GRPC_ARG_HTTP2_MAX_PINGS_WITHOUT_DATA, 0);
  if (!o_.tls_server_name.empty()) args.SetSslTargetNameOverride(o_.tls_server_name);
  channel_ = grpc::CreateCustomChannel(o_.target, creds, args);
}

void Channel::prepare(grpc::ClientContext& c, double timeout_s) const {
  if (timeout_s > 0.0)
    c.set_deadline(std::chrono::system_clock::now() +
                   std::chrono::milliseconds(static_cast<long>(timeout_s * 1e3)));
  if (!o_.token.empty()) c.AddMetadata("authorization", "Bearer " + o_.token);
}

}  // namespace vfreg::client
