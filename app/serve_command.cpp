// graspscope serve PATH...: the local web viewer of every run and dataset under PATH, served
// until SIGINT or SIGTERM.
#include <pthread.h>
#include <pwd.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>

#include "commands.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/serve/viewer_server.hpp"
#include "shared_options.hpp"

extern char** environ;

namespace graspscope::app {
namespace {

struct ServeCommandOptions {
  std::vector<std::string> paths;
  std::string host = "127.0.0.1";
  int port = 8765;
  std::string token = "auto";
  std::string store;  // default: labels.sqlite in the first PATH
  std::string user;   // default: the operating system's user name
  bool open_browser = false;
  bool json = false;
};

// The login name, as labels are by: $USER, else the password database's name for this uid.
std::string os_user() {
  if (const char* user = std::getenv("USER"); user && *user) return user;
  if (const passwd* entry = getpwuid(geteuid())) return entry->pw_name;
  return "user";
}

// xdg-open (or $BROWSER) on the URL, when this session has a display to show it on.
void open_browser(const std::string& url) {
  const char* browser = std::getenv("BROWSER");
  if (!browser && !std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY")) {
    std::cerr << "graspscope: warning: --open-browser: no display here; open the URL yourself\n";
    return;
  }
  const std::string program = browser ? browser : "xdg-open";
  char* argv[] = {const_cast<char*>(program.c_str()), const_cast<char*>(url.c_str()), nullptr};
  pid_t pid = 0;
  if (posix_spawnp(&pid, program.c_str(), nullptr, nullptr, argv, environ) != 0)
    std::cerr << "graspscope: warning: --open-browser: cannot run " << program << "\n";
}

int run(const ServeCommandOptions& o) {
  serve::ServeOptions options;
  for (const std::string& p : o.paths) options.roots.emplace_back(p);
  options.host = o.host;
  options.port = o.port;
  options.store = o.store.empty() ? std::filesystem::path(o.paths.front()) / "labels.sqlite"
                                  : std::filesystem::path(o.store);
  options.user = o.user.empty() ? os_user() : o.user;
  if (o.token == "auto")
    options.token = serve::make_access_token();
  else if (o.token != "none")
    options.token = o.token;
  if (o.token != "auto" && o.token != "none" && o.token.size() < 16)
    throw Error("--token: expected auto, none or a secret of at least 16 characters");
  // SIGINT and SIGTERM are taken by one thread that stops the server; the server's own threads
  // inherit the mask and never see them. A shell starts background jobs with SIGINT ignored,
  // which would discard it: restored, so `kill -INT` stops a server started with & too.
  std::signal(SIGINT, SIG_DFL);
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  serve::ViewerServer server(options);
  const int port = server.bind();
  if (!serve::is_loopback_host(options.host))
    std::cerr << "graspscope: warning: serving on " << options.host
              << ", reachable from other machines: anyone with the URL's token can read every "
                 "run under the served folders\n";
  const std::string url = server.url();
  if (o.json)
    std::cout << nlohmann::json{{"url", url}, {"port", port}, {"pid", getpid()}}.dump()
              << std::endl;
  else
    std::cout << "graspscope: serving " << o.paths.size() << " folder"
              << (o.paths.size() > 1 ? "s" : "") << " at " << url
              << "  (Ctrl-C stops; from another machine: ssh -L " << port << ":127.0.0.1:" << port
              << " THIS_HOST, then open the URL there)" << std::endl;
  if (o.open_browser) open_browser(url);
  std::thread watcher([&] {
    int signal = 0;
    sigwait(&signals, &signal);
    server.stop();
  });
  server.serve();
  pthread_kill(watcher.native_handle(), SIGTERM);  // wakes it when serve() ended on its own
  watcher.join();
  return 0;
}

}  // namespace

void add_serve_command(CLI::App& app, Action& action) {
  auto options = std::make_shared<ServeCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "serve",
      "Serve the web viewer of every graspscope output folder (sessions, sample, score and "
      "render outputs, audits, confusions) and Dex-Net tensor dataset under PATH, with labelling "
      "of grasps and datapoints into a SQLite store: print its URL (with an access token) and "
      "serve until Ctrl-C or SIGTERM. Binds 127.0.0.1; from another "
      "machine, forward the port over SSH (ssh -L 8765:127.0.0.1:8765 HOST).");
  cmd->add_option("PATH", options->paths, "Folders to index (searched below, links not followed)")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--host", options->host,
                  "Address to bind; any other than 127.0.0.1 needs a token and warns")
      ->capture_default_str();
  cmd->add_option("--port", options->port, "Port to listen on (0: any free port)")
      ->capture_default_str()
      ->check(CLI::Range(0, 65535));
  cmd->add_option("--token", options->token,
                  "auto (a random token in the URL, then a cookie), none (loopback only), or "
                  "your own secret of 16 or more characters")
      ->capture_default_str();
  cmd->add_option("--store", options->store,
                  "The label store, a SQLite file created if missing (default: labels.sqlite in "
                  "the first PATH)");
  cmd->add_option("--user", options->user,
                  "Who the page's labels are by (default: your login name)");
  cmd->add_flag("--open-browser", options->open_browser,
                "Open the URL in this machine's browser (needs a display)");
  add_json_flag(*cmd, options->json,
                "Print {\"url\", \"port\", \"pid\"} on stdout as one line instead of the message");
  cmd->callback([&action, options] { action = [options] { return run(*options); }; });
}

}  // namespace graspscope::app
