// Fuzz target: the viewer server's request handling, from the bytes on the wire. Each input is
// one HTTP request (request line, headers, body) sent over a fresh loopback connection to a
// ViewerServer serving a copy of serve_requests/root (a tiny session run, a Dex-Net dataset and
// its audit) with a label store. In the input, @SESSION-RUN-ID@, @DATASET-RUN-ID@ and
// @AUDIT-RUN-ID@@@ stand for those runs' ids (they depend on the copy's path; each is as long as
// an id, so that a body's Content-Length holds) and @TOKEN@ for the access token in a header. A
// finding is a crash, a sanitizer report, an answer of 500 or more (503, the store unavailable,
// aside), no answer within 6 s, or a server that does not answer the plain request after it.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "fuzz_support.hpp"
#include "graspscope/serve/viewer_server.hpp"

namespace {

namespace fs = std::filesystem;
constexpr char kToken[] = "0123456789abcdef0123456789abcdef";

[[noreturn]] void finding(const std::string& what) {
  std::fprintf(stderr, "serve_requests finding: %s\n", what.c_str());
  std::abort();
}

// Whether answer holds a whole response: its head and as many body bytes as it says (none to a
// HEAD request, which is answered with the head alone).
bool complete(const std::string& answer, bool head_request) {
  const std::size_t head_end = answer.find("\r\n\r\n");
  if (head_end == std::string::npos) return false;
  if (head_request) return true;
  std::size_t length = 0;
  for (const char* name : {"\r\nContent-Length: ", "\r\ncontent-length: "})
    if (const std::size_t at = answer.find(name); at != std::string::npos && at < head_end)
      length = std::strtoull(answer.c_str() + at + std::strlen(name), nullptr, 10);
  return answer.size() >= head_end + 4 + length;
}

// Whether request is cut short by its own framing, so that the server would only wait for the
// rest: no end of its head, a body shorter than its Content-Length, or a POST, PUT or PATCH with
// neither Content-Length nor Transfer-Encoding (read until the stream ends). A request with a
// Transfer-Encoding counts as whole: the server may answer it (the 1 s grace covers the rest).
bool cut_short(const std::string& request) {
  const std::size_t head_end = request.find("\r\n\r\n");
  if (head_end == std::string::npos) return true;
  std::string head = request.substr(0, head_end);
  for (char& c : head) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (head.find("\r\ntransfer-encoding:") != std::string::npos) return false;
  const std::size_t at = head.find("\r\ncontent-length:");
  if (at == std::string::npos)
    return head.rfind("post ", 0) == 0 || head.rfind("put ", 0) == 0 ||
           head.rfind("patch ", 0) == 0;
  const std::size_t length = std::strtoull(head.c_str() + at + 17, nullptr, 10);
  return request.size() - (head_end + 4) < length;
}

// The bytes of the first answer to request. The connection stays open (HTTP/1.1 keeps it alive)
// until a whole answer is in. A request cut short gets the end of the stream at once, and any
// other that the server still waits on after 1 s (it reads the request otherwise than
// cut_short does) gets it then; the server then has 5 s to answer or close. (The end of
// the stream must not come sooner: the server does not answer a client that has closed its
// side.)
std::string answer_to(int port, const std::string& request) {
  const int socket_fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (socket_fd < 0) finding("no socket");
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(socket_fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0)
    finding("the server does not accept connections");
  for (std::size_t sent = 0; sent < request.size();) {
    const ssize_t n = ::send(socket_fd, request.data() + sent, request.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) break;  // the server closed early: it may answer a request before its body
    sent += static_cast<std::size_t>(n);
  }
  std::string answer;
  bool ended = cut_short(request);
  if (ended) ::shutdown(socket_fd, SHUT_WR);
  const bool head_request = request.rfind("HEAD ", 0) == 0;
  for (int waited_ms = 0; !complete(answer, head_request);) {
    pollfd p{socket_fd, POLLIN, 0};
    if (::poll(&p, 1, 100) <= 0) {
      waited_ms += 100;
      if (waited_ms >= 1000 && !ended) {
        ::shutdown(socket_fd, SHUT_WR);
        ended = true;
      }
      if (waited_ms >= 6000) finding("no answer within 6 s");
      continue;
    }
    char buffer[65536];
    const ssize_t n = ::recv(socket_fd, buffer, sizeof buffer, 0);
    if (n <= 0) break;  // closed
    answer.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(socket_fd);
  return answer;
}

// The status of an HTTP answer, 0 when there is none (the server closed without answering).
int status_of(const std::string& answer) {
  int status = 0;
  if (std::sscanf(answer.c_str(), "HTTP/1.%*d %d", &status) != 1) return 0;
  return status;
}

std::string plain_get(const std::string& path) {
  return "GET " + path + " HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Graspscope-Token: " + kToken +
         "\r\nConnection: close\r\n\r\n";
}

struct Served {
  fs::path root = fs::temp_directory_path() / ("graspscope-fuzz-serve-" + std::to_string(getpid()));
  std::unique_ptr<graspscope::serve::ViewerServer> server;
  std::thread thread;
  int port = 0;
  std::map<std::string, std::string> ids;  // placeholder -> id

  Served() {
    fs::remove_all(root);
    fs::create_directories(root);
    fs::copy(fs::path(GRASPSCOPE_FUZZ_DIR) / "serve_requests" / "root", root / "runs",
             fs::copy_options::recursive);
    graspscope::serve::ServeOptions options;
    options.roots = {root / "runs"};
    options.port = 0;
    options.token = kToken;
    options.store = root / "labels.sqlite";
    options.user = "fuzzer";
    server = std::make_unique<graspscope::serve::ViewerServer>(options);
    port = server->bind();
    thread = std::thread([this] { server->serve(); });
    const std::string runs = answer_to(port, plain_get("/api/runs"));
    const auto body = nlohmann::json::parse(runs.substr(runs.find("\r\n\r\n") + 4));
    for (const auto& run : body.at("runs")) {
      const std::string name = fs::path(run.at("name").get<std::string>()).filename().string();
      if (name == "session") ids["@SESSION-RUN-ID@"] = run.at("id");
      if (name == "dataset") ids["@DATASET-RUN-ID@"] = run.at("id");
      if (name == "audit") ids["@AUDIT-RUN-ID@@@"] = run.at("id");
    }
    if (ids.size() != 3) finding("the fixture's runs are not all indexed: " + runs);
    ids["@TOKEN@"] = kToken;
  }
  ~Served() {
    server->stop();
    thread.join();
    std::error_code ignored;
    fs::remove_all(root, ignored);
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static Served served;
  std::string request(graspscope::fuzz::as_text(data, size));
  for (const auto& [placeholder, id] : served.ids)
    for (std::size_t at = request.find(placeholder); at != std::string::npos;
         at = request.find(placeholder, at + id.size()))
      request.replace(at, placeholder.size(), id);
  const int status = status_of(answer_to(served.port, request));
  if (status >= 500 && status != 503) finding("answered " + std::to_string(status));
  if (status_of(answer_to(served.port, plain_get("/api/runs"))) != 200)
    finding("the server stopped answering after the request");
  return 0;
}
