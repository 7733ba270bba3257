#include "vfreg/client/channel.hpp"

#include <algorithm>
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

bool ipv4_literal(const std::string& host) {
  int dots = 0;
  for (char c : host) {
    if (c == '.') ++dots;
    else if (c < '0' || c > '9') return false;
  }
  return dots == 3;
}

}  // namespace

std::string grpc_target(const std::string& server) {
  for (const char* scheme : {"dns:", "ipv4:", "ipv6:", "unix:", "unix-abstract:"})
    if (server.rfind(scheme, 0) == 0) return server;
  if (server.find(',') == std::string::npos) return server;
  // Several replicas: gRPC's ipv4:/ipv6: lists, which round_robin spreads calls over.
  bool v4 = true, v6 = true;
  std::size_t start = 0;
  while (start <= server.size()) {
    const std::size_t comma = std::min(server.find(',', start), server.size());
    const std::string one = server.substr(start, comma - start);
    const std::size_t colon = one.rfind(':');
    const std::string host = colon == std::string::npos ? one : one.substr(0, colon);
    if (colon == std::string::npos || colon + 1 == one.size())
      v4 = v6 = false;
    v4 = v4 && ipv4_literal(host);
    v6 = v6 && host.size() > 2 && host.front() == '[' && host.back() == ']';
    start = comma + 1;
  }
  if (!v4 && !v6)
    throw ClientError(grpc::StatusCode::INVALID_ARGUMENT,
                      "--server " + server +
                          ": several addresses must each be an IP literal with a port "
                          "(127.0.0.1:50051,127.0.0.1:50052); for a name that resolves to several, "
                          "give dns:///NAME:PORT");
  return (v4 ? "ipv4:" : "ipv6:") + server;
}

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
  // Every address the target names or resolves to (replicas) gets calls in turn; one that goes
  // away is skipped, so a retried call or a resumed watch lands on another.
  args.SetLoadBalancingPolicyName("round_robin");
  // Subchannels of this channel's own: another channel's failed connection to the same address
  // (in its reconnect backoff) must not fail this one's calls. And a replica that comes back is
  // tried again within 0.2 s doubling to 5 s, not gRPC's default of 1 s growing to 2 minutes.
  // (Not GRPC_ARG_MIN_RECONNECT_BACKOFF_MS: that is also each attempt's connect timeout, 20 s.)
  args.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
  args.SetInt(GRPC_ARG_INITIAL_RECONNECT_BACKOFF_MS, 200);
  args.SetInt(GRPC_ARG_MAX_RECONNECT_BACKOFF_MS, 5000);
  channel_ = grpc::CreateCustomChannel(grpc_target(o_.target), creds, args);
}

void Channel::prepare(grpc::ClientContext& c, double timeout_s) const {
  if (timeout_s > 0.0)
    c.set_deadline(std::chrono::system_clock::now() +
                   std::chrono::milliseconds(static_cast<long>(timeout_s * 1e3)));
  if (!o_.token.empty()) c.AddMetadata("authorization", "Bearer " + o_.token);
}

}  // namespace vfreg::client
