// A bearer token on every call but health, TLS and mutual TLS, with certificates made by openssl
// for the test (nothing committed).

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "test_server.hpp"

namespace vfreg::service {
namespace {

namespace fs = std::filesystem;
using testing::code_of;
using testing::TestServer;

TEST(Security, TokenIsRequiredOnEveryCallButHealth) {
  const fs::path dir = testing::fresh_dir("token");
  std::ofstream(dir / "token") << "correct-horse\n";
  TestServer s([&](ServerConfig& c) { c.token_file = (dir / "token").string(); });
  auto none = s.options();
  auto wrong = s.options();
  wrong.token = "battery-staple";
  auto right = s.options();
  right.token = "correct-horse";
  EXPECT_TRUE(client::Client(none).health());  // health needs no token
  EXPECT_EQ(code_of([&] { client::Client(none).list_models(); }),
            grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(code_of([&] { client::Client(wrong).list_models(); }),
            grpc::StatusCode::UNAUTHENTICATED);
  const geometry::PointSet p{phantom::blob_mesh(1).vertices, {}};
  registration::ModeOptions o;
  o.mode = registration::Mode::rigid;
  EXPECT_EQ(code_of([&] { client::Client(none).register_points(p, p, o); }),
            grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(code_of([&] { client::Client(none).get_fixture("m"); }),
            grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(code_of([&] { client::Client(right).list_models(); }), grpc::StatusCode::OK);
  EXPECT_EQ(code_of([&] { client::Client(right).register_points(p, p, o); }), grpc::StatusCode::OK);
  EXPECT_EQ(s.server->counters().accepted, 1);  // the refused calls queued nothing
  fs::remove_all(dir);
}

class Tls : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = testing::fresh_dir("tls");
    const std::string d = dir_.string();
    const std::string key = " -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes";
    const std::string script =
        "cd " + d +
        " && "
        "openssl req -x509" +
        key +
        " -keyout ca.key -out ca.pem -days 2 -subj /CN=vfreg-test-ca && "
        "openssl req" +
        key +
        " -keyout server.key -out server.csr -subj /CN=localhost && "
        "printf 'subjectAltName=IP:127.0.0.1,DNS:localhost' > san.ext && "
        "openssl x509 -req -in server.csr -CA ca.pem -CAkey ca.key -CAcreateserial -out server.pem "
        "-days 2 -extfile san.ext && "
        "openssl req" +
        key +
        " -keyout client.key -out client.csr -subj /CN=vfreg-client && "
        "openssl x509 -req -in client.csr -CA ca.pem -CAkey ca.key -CAcreateserial -out client.pem "
        "-days 2";
    ok_ = std::system(("(" + script + ") > " + d + "/openssl.log 2>&1").c_str()) == 0;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static std::string f(const char* name) { return (dir_ / name).string(); }
  static fs::path dir_;
  static bool ok_;
};
fs::path Tls::dir_;
bool Tls::ok_ = false;

TEST_F(Tls, ServerCertificateIsCheckedAndPlainTextRefused) {
  ASSERT_TRUE(ok_) << "openssl failed; see " << f("openssl.log");
  TestServer s([&](ServerConfig& c) {
    c.tls_cert = f("server.pem");
    c.tls_key = f("server.key");
  });
  auto plain = s.options();
  plain.call_timeout_s = 2.0;
  EXPECT_NE(code_of([&] { client::Client(plain).list_models(); }), grpc::StatusCode::OK);
  auto tls = s.options();
  tls.tls_ca = f("ca.pem");
  EXPECT_EQ(code_of([&] { client::Client(tls).list_models(); }), grpc::StatusCode::OK);
  EXPECT_TRUE(client::Client(tls).health());
  // A CA that did not sign the server's certificate: refused.
  auto other = s.options();
  other.tls_ca = f("client.pem");
  other.call_timeout_s = 2.0;
  EXPECT_NE(code_of([&] { client::Client(other).list_models(); }), grpc::StatusCode::OK);
}

TEST_F(Tls, MutualTlsNeedsAClientCertificate) {
  ASSERT_TRUE(ok_) << "openssl failed; see " << f("openssl.log");
  TestServer s([&](ServerConfig& c) {
    c.tls_cert = f("server.pem");
    c.tls_key = f("server.key");
    c.client_ca = f("ca.pem");
  });
  auto anonymous = s.options();
  anonymous.tls_ca = f("ca.pem");
  anonymous.call_timeout_s = 2.0;
  EXPECT_NE(code_of([&] { client::Client(anonymous).list_models(); }), grpc::StatusCode::OK);
  auto with_cert = anonymous;
  with_cert.tls_cert = f("client.pem");
  with_cert.tls_key = f("client.key");
  EXPECT_EQ(code_of([&] { client::Client(with_cert).list_models(); }), grpc::StatusCode::OK);
}

TEST(Security, UnreadableTlsFilesAreAClearClientError) {
  client::ClientOptions o;
  o.tls_ca = "/nonexistent/ca.pem";
  try {
    client::Client c(o);
    FAIL();
  } catch (const client::ClientError& e) {
    EXPECT_EQ(e.code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_NE(std::string(e.what()).find("/nonexistent/ca.pem"), std::string::npos);
  }
}

}  // namespace
}  // namespace vfreg::service
