#include "graspscope/serve/viewer_server.hpp"

#include <arpa/inet.h>

#include <fstream>
#include <iostream>

#include "access_guard.hpp"
#include "api_error.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/export/viewer_page.hpp"
#include "graspscope/serve/label_store.hpp"
#include "http_library.hpp"
#include "run_catalogue.hpp"
#include "viewer_api.hpp"

namespace graspscope::serve {
namespace fs = std::filesystem;
namespace {

constexpr std::size_t kMaxBody = 64 * 1024;  // the API reads no bodies yet; labels will be small
constexpr char kPagePolicy[] =
    "default-src 'none'; script-src 'unsafe-inline'; style-src 'unsafe-inline'; "
    "img-src 'self' data:; connect-src 'self'; base-uri 'none'; form-action 'none'";

}  // namespace

std::string json_text(const nlohmann::json& body) {
  return body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

void answer_json(httplib::Response& response, const nlohmann::json& body) {
  response.set_content(json_text(body), kJsonType);
}

void answer_error(httplib::Response& response, int status, const std::string& message) {
  response.status = status;
  answer_json(response, {{"error", message}});
}

void add_api_route(httplib::Server& server, const std::string& pattern, ApiHandler handler) {
  server.Get(pattern,
             [handler = std::move(handler)](const httplib::Request& req, httplib::Response& res) {
               try {
                 handler(req, res);
               } catch (const ApiError& e) {
                 answer_error(res, e.status(), e.what());
               } catch (const Error& e) {
                 answer_error(res, 400, e.what());
               } catch (const std::exception& e) {
                 answer_error(res, 500, e.what());
               }
             });
}

void add_api_post_route(httplib::Server& server, const std::string& pattern,
                        ApiPostHandler handler) {
  server.Post(pattern, [handler = std::move(handler)](const httplib::Request& req,
                                                      httplib::Response& res) {
    try {
      // A page of another site may post here (a form, a fetch in no-cors mode): a browser names
      // it in Origin, and only JSON bodies, which such a page cannot send without asking, count.
      const std::string origin = req.get_header_value("Origin");
      if (!origin.empty() && origin != "null" && origin != "http://" + req.get_header_value("Host"))
        throw ApiError(403, "a request from another origin (" + origin.substr(0, 100) + ")");
      if (req.get_header_value("Content-Type").rfind("application/json", 0) != 0)
        throw ApiError(415, "the body must be JSON (Content-Type: application/json)");
      const nlohmann::json body = nlohmann::json::parse(req.body, nullptr, false);
      if (!body.is_object()) throw ApiError(400, "body: not a JSON object");
      handler(body, req, res);
    } catch (const ApiError& e) {
      answer_error(res, e.status(), e.what());
    } catch (const Error& e) {
      answer_error(res, 400, e.what());
    } catch (const RunError& e) {
      std::cerr << "graspscope: error: " << e.what() << std::endl;
      answer_error(res, 503, e.what());
    } catch (const std::exception& e) {
      answer_error(res, 500, e.what());
    }
  });
}

void ServeOptions::validate() const {
  if (roots.empty()) throw Error("serve: name at least one folder to serve");
  for (const fs::path& root : roots) {
    std::error_code ec;
    if (!fs::is_directory(root, ec)) throw_file_error(root, "is not a folder to serve");
  }
  if (port < 0 || port > 65535)
    throw Error("--port: expected 0 .. 65535, found " + std::to_string(port));
  if (!is_loopback_host(host) && token.empty())
    throw Error("--host " + host + ": serving beyond this machine needs a token (--token auto)");
  check_label("unsure", user, "", {});
  if (store.empty()) throw Error("serve: no label store named");
}

bool is_loopback_host(const std::string& host) {
  if (host == "localhost" || host == "::1") return true;
  in_addr address{};
  return inet_pton(AF_INET, host.c_str(), &address) == 1 && (ntohl(address.s_addr) >> 24) == 127;
}

std::string make_access_token() {
  std::ifstream random("/dev/urandom", std::ios::binary);
  unsigned char bytes[16];
  if (!random.read(reinterpret_cast<char*>(bytes), sizeof bytes))
    throw RunError("cannot read /dev/urandom for an access token");
  std::string token;
  for (const unsigned char b : bytes) {
    char hex[3];
    std::snprintf(hex, sizeof hex, "%02x", b);
    token += hex;
  }
  return token;
}

struct ViewerServer::Impl {
  explicit Impl(ServeOptions o)
      : options(std::move(o)),
        catalogue(options.roots),
        labels(open_labels(options)),
        api(catalogue, labels),
        guard(options.token, options.host) {}
  // The store, or why there is none: a store that cannot be written leaves the viewer serving,
  // and every label answered with the reason. One that is not a store is bad input (Error).
  static LabelSink open_labels(const ServeOptions& o) {
    LabelSink sink;
    sink.user = o.user;
    try {
      sink.store = LabelStore::open(o.store);
    } catch (const RunError& e) {
      sink.problem = e.what();
      std::cerr << "graspscope: warning: labels cannot be saved: " << e.what() << std::endl;
    }
    return sink;
  }
  ServeOptions options;
  RunCatalogue catalogue;
  LabelSink labels;
  ViewerApi api;
  AccessGuard guard;
  httplib::Server server;
  int port = 0;
};

ViewerServer::ViewerServer(ServeOptions options) {
  options.validate();
  impl_ = std::make_unique<Impl>(std::move(options));
  httplib::Server& s = impl_->server;
  s.set_tcp_nodelay(true);  // without it keep-alive requests stall on Nagle's algorithm
  s.set_payload_max_length(kMaxBody);
  s.set_read_timeout(5, 0);
  s.set_write_timeout(10, 0);
  s.set_keep_alive_max_count(100);
  s.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    res.set_header("X-Content-Type-Options", "nosniff");
    res.set_header("Cache-Control", "no-store");
    return impl_->guard.admit(req, res) ? httplib::Server::HandlerResponse::Unhandled
                                        : httplib::Server::HandlerResponse::Handled;
  });
  s.set_error_handler(
      httplib::Server::HandlerWithResponse([](const httplib::Request& req, httplib::Response& res) {
        if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
        const std::string what = res.status == 404   ? "no such page or API route: " + req.path
                                 : res.status == 413 ? "request body too large"
                                 : res.status == 414 ? "request URI too long"
                                                     : "bad request";
        answer_error(res, res.status, what.substr(0, 300));
        return httplib::Server::HandlerResponse::Handled;
      }));
  s.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr) {
    answer_error(res, 500, "the server failed on this request");
  });
  s.Get("/", [](const httplib::Request&, httplib::Response& res) {
    res.set_header("Content-Security-Policy", kPagePolicy);
    res.set_content(exporting::served_viewer_page(), "text/html; charset=utf-8");
  });
  impl_->api.add_routes(s);
}

ViewerServer::~ViewerServer() = default;

int ViewerServer::bind() {
  Impl& i = *impl_;
  i.port = i.options.port == 0
               ? i.server.bind_to_any_port(i.options.host)
               : (i.server.bind_to_port(i.options.host, i.options.port) ? i.options.port : -1);
  if (i.port <= 0)
    throw RunError("cannot listen on " + i.options.host + ":" + std::to_string(i.options.port) +
                   " (in use, or not an address of this machine)");
  i.guard.set_port(i.port);
  i.catalogue.scan();
  return i.port;
}

void ViewerServer::serve() {
  GS_CHECK(impl_->port > 0, "bind() before serve()");
  impl_->server.listen_after_bind();
}

void ViewerServer::stop() { impl_->server.stop(); }

std::string ViewerServer::url() const {
  const Impl& i = *impl_;
  const std::string host =
      i.options.host.find(':') != std::string::npos ? "[" + i.options.host + "]" : i.options.host;
  std::string url = "http://" + host + ":" + std::to_string(i.port) + "/";
  if (!i.options.token.empty()) url += "?token=" + i.options.token;
  return url;
}

}  // namespace graspscope::serve
