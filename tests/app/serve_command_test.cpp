// `graspscope serve` as a user starts and stops it: refused setups exit 2 with one line, and a
// running server stops cleanly (exit 0) on SIGINT and on SIGTERM.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace graspscope {
namespace {

using testing::quoted;

TEST(ServeCommand, RefusesAMissingFolderAndAnExposedServerWithoutAToken) {
  testing::ScratchDir dir;
  const auto missing = testing::run_graspscope("serve " + quoted(dir / "missing"));
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("missing"), std::string::npos) << missing.err;
  const auto exposed =
      testing::run_graspscope("serve " + quoted(dir.path()) + " --host 192.0.2.1 --token none");
  EXPECT_EQ(exposed.exit_code, 2);
  EXPECT_NE(exposed.err.find("needs a token"), std::string::npos) << exposed.err;
  EXPECT_EQ(std::count(exposed.err.begin(), exposed.err.end(), '\n'), 1) << exposed.err;
  const auto weak = testing::run_graspscope("serve " + quoted(dir.path()) + " --token short");
  EXPECT_EQ(weak.exit_code, 2);
}

// Starts the server in the background, reads its one line, sends the signal, waits for it.
TEST(ServeCommand, StopsCleanlyOnSigintAndSigterm) {
  testing::ScratchDir dir;
  for (const std::string signal : {"INT", "TERM"}) {
    const std::string script =
        "exec 3< <(" + std::string(GRASPSCOPE_BINARY) + " serve " + quoted(dir.path()) +
        " --port 0 --json; echo exit=$?); read -t 10 line <&3; echo \"$line\"; "
        "pid=$(echo \"$line\" | sed 's/.*\"pid\":\\([0-9]*\\).*/\\1/'); kill -" +
        signal + " $pid; timeout 10 cat <&3";
    const auto r = testing::run_command("bash -c " + testing::shell_quote(script));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string first = r.out.substr(0, r.out.find('\n'));
    const nlohmann::json started = nlohmann::json::parse(first);
    EXPECT_EQ(started.at("url").get<std::string>().find("http://127.0.0.1:"), 0u);
    EXPECT_NE(started.at("url").get<std::string>().find("?token="), std::string::npos);
    EXPECT_NE(r.out.find("exit=0"), std::string::npos) << signal << ": " << r.out;
  }
}

}  // namespace
}  // namespace graspscope
