// Certificate verification is off on purpose: the certificate is made up on the spot; the tests
// are about the server speaking TLS, not about trust.
#include "tls_client.hpp"

#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>

#include <cstdio>
#include <memory>
#include <stdexcept>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/ssl.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/ssl.hpp>
#include <boost/beast/websocket.hpp>
#include <boost/beast/websocket/ssl.hpp>

namespace ptzcov::api_test {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace ssl = asio::ssl;
using tcp = asio::ip::tcp;

namespace {

template <class T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const { Free(p); }
};
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Cert = std::unique_ptr<X509, Deleter<X509, X509_free>>;

void check(bool ok, const char* what) {
  if (!ok) throw std::runtime_error(std::string("self-signed certificate: ") + what);
}

void write_pem(const std::filesystem::path& path, const std::function<int(FILE*)>& write) {
  FILE* f = std::fopen(path.c_str(), "wb");
  check(f != nullptr, "cannot open the output file");
  const int ok = write(f);
  std::fclose(f);
  check(ok == 1, "PEM write failed");
}

// Runs `ioc` until `done` or the timeout.
bool run_until(asio::io_context& ioc, const bool& done, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  ioc.restart();
  while (!done && std::chrono::steady_clock::now() < deadline) {
    ioc.run_one_until(deadline);
    if (ioc.stopped()) ioc.restart();
  }
  return done;
}

ssl::context client_context() {
  ssl::context ctx(ssl::context::tls_client);
  ctx.set_verify_mode(ssl::verify_none);
  return ctx;
}

}  // namespace

void write_self_signed(const std::filesystem::path& dir) {
  Key key(EVP_EC_gen("P-256"));
  check(key != nullptr, "key generation failed");
  Cert cert(X509_new());
  check(cert != nullptr, "X509_new failed");
  X509_set_version(cert.get(), 2);
  ASN1_INTEGER_set(X509_get_serialNumber(cert.get()), 1);
  X509_gmtime_adj(X509_getm_notBefore(cert.get()), -60);
  X509_gmtime_adj(X509_getm_notAfter(cert.get()), 24 * 3600);
  X509_set_pubkey(cert.get(), key.get());
  X509_NAME* name = X509_get_subject_name(cert.get());
  X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_ASC,
                             reinterpret_cast<const unsigned char*>("127.0.0.1"), -1, -1, 0);
  X509_set_issuer_name(cert.get(), name);
  X509_EXTENSION* san = X509V3_EXT_conf_nid(nullptr, nullptr, NID_subject_alt_name, "IP:127.0.0.1");
  check(san != nullptr, "subjectAltName");
  X509_add_ext(cert.get(), san, -1);
  X509_EXTENSION_free(san);
  check(X509_sign(cert.get(), key.get(), EVP_sha256()) > 0, "signing failed");
  std::filesystem::create_directories(dir);
  write_pem(dir / "cert.pem", [&](FILE* f) { return PEM_write_X509(f, cert.get()); });
  write_pem(dir / "key.pem", [&](FILE* f) {
    return PEM_write_PrivateKey(f, key.get(), nullptr, nullptr, 0, nullptr, nullptr);
  });
}

std::optional<HttpReply> tls_request(unsigned short port, const std::string& method,
                                     const std::string& target, const Headers& headers,
                                     std::chrono::milliseconds timeout) {
  asio::io_context ioc;
  auto ctx = client_context();
  beast::ssl_stream<beast::tcp_stream> stream(ioc, ctx);
  http::request<http::string_body> req;
  req.method_string(method);
  req.target(target);
  req.version(11);
  req.set(http::field::host, "127.0.0.1");
  req.set(http::field::connection, "close");
  for (const auto& [k, v] : headers) req.insert(k, v);
  req.prepare_payload();
  http::response<http::string_body> res;
  beast::flat_buffer buffer;
  bool done = false;
  beast::error_code result;
  const auto finish = [&](beast::error_code ec) {
    result = ec;
    done = true;
  };
  beast::get_lowest_layer(stream).expires_after(timeout);
  beast::get_lowest_layer(stream).async_connect(
      tcp::endpoint(asio::ip::make_address("127.0.0.1"), port), [&](beast::error_code ec) {
        if (ec) return finish(ec);
        stream.async_handshake(ssl::stream_base::client, [&](beast::error_code e1) {
          if (e1) return finish(e1);
          http::async_write(stream, req, [&](beast::error_code e2, std::size_t) {
            if (e2) return finish(e2);
            http::async_read(stream, buffer, res,
                             [&](beast::error_code e3, std::size_t) { finish(e3); });
          });
        });
      });
  if (!run_until(ioc, done, timeout + 1s) || result) return std::nullopt;
  HttpReply r;
  r.status = static_cast<int>(res.result_int());
  for (const auto& f : res)
    r.headers.emplace_back(std::string(f.name_string()), std::string(f.value()));
  r.body = res.body();
  return r;
}

std::optional<std::string> wss_first_message(unsigned short port,
                                             const std::vector<std::string>& protocols,
                                             std::chrono::milliseconds timeout) {
  asio::io_context ioc;
  auto ctx = client_context();
  websocket::stream<beast::ssl_stream<beast::tcp_stream>> ws(ioc, ctx);
  std::string offered;
  for (const auto& p : protocols) offered += (offered.empty() ? "" : ", ") + p;
  ws.set_option(websocket::stream_base::decorator([offered](websocket::request_type& req) {
    req.set(http::field::sec_websocket_protocol, offered);
  }));
  beast::flat_buffer buffer;
  bool done = false;
  beast::error_code result;
  const auto finish = [&](beast::error_code ec) {
    result = ec;
    done = true;
  };
  beast::get_lowest_layer(ws).expires_after(timeout);
  beast::get_lowest_layer(ws).async_connect(
      tcp::endpoint(asio::ip::make_address("127.0.0.1"), port), [&](beast::error_code ec) {
        if (ec) return finish(ec);
        ws.next_layer().async_handshake(ssl::stream_base::client, [&](beast::error_code e1) {
          if (e1) return finish(e1);
          beast::get_lowest_layer(ws).expires_never();
          ws.async_handshake("127.0.0.1", "/api/v1/stream", [&](beast::error_code e2) {
            if (e2) return finish(e2);
            ws.async_read(buffer, [&](beast::error_code e3, std::size_t) { finish(e3); });
          });
        });
      });
  if (!run_until(ioc, done, timeout + 1s) || result) return std::nullopt;
  return beast::buffers_to_string(buffer.data());
}

}  // namespace ptzcov::api_test
