// The local web viewer of `graspscope serve`: an HTTP server (cpp-httplib) that indexes every
// graspscope output folder and Dex-Net tensor dataset under its roots and answers the viewer's
// page and its API. It binds 127.0.0.1 unless told otherwise, checks an access token on every
// request when it has one, serves only the files its index lists, and answers a bad request
// with a 4xx and a JSON error, then goes on serving.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "graspscope/serve/export.hpp"

namespace graspscope::serve {

struct GRASPSCOPE_SERVE_API ServeOptions {
  std::vector<std::filesystem::path> roots;  // folders to index, at least one
  std::string host = "127.0.0.1";
  int port = 8765;              // 0: any free port
  std::string token;            // empty: no token (loopback only)
  std::filesystem::path store;  // the label store (label_store.hpp), opened or created
  std::string user = "user";    // who labels made in the page are by, unless it names another
  // Error naming the root that is not a folder, a non-loopback host without a token, or a bad
  // user name.
  void validate() const;
};

// True for 127.0.0.1, ::1, localhost and the rest of 127.0.0.0/8.
GRASPSCOPE_SERVE_API bool is_loopback_host(const std::string& host);

// 32 hex digits from the operating system's random source.
GRASPSCOPE_SERVE_API std::string make_access_token();

class GRASPSCOPE_SERVE_API ViewerServer {
 public:
  explicit ViewerServer(ServeOptions options);  // validates them
  ~ViewerServer();
  ViewerServer(const ViewerServer&) = delete;
  ViewerServer& operator=(const ViewerServer&) = delete;

  // Binds host:port and returns the port; RunError naming the address when it cannot.
  int bind();
  // Serves until stop() (from any thread); bind() first.
  void serve();
  void stop();
  // http://HOST:PORT/ with ?token=... when there is a token.
  std::string url() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspscope::serve
