#include "graspscope/core/json_file.hpp"

#include <gtest/gtest.h>

#include "graspscope/core/error.hpp"
#include "test_support.hpp"

namespace graspscope {
namespace {

TEST(JsonFile, RoundTrip) {
  testing::ScratchDir dir;
  write_json_file(dir / "x.json", {{"b", 2}, {"a", {1.5, "s"}}});
  const auto back = read_json_file(dir / "x.json");
  EXPECT_EQ(back["b"], 2);
  EXPECT_EQ(back["a"][1], "s");
  // Keys are sorted, so the same value always gives the same bytes.
  EXPECT_LT(testing::read_text(dir / "x.json").find("\"a\""),
            testing::read_text(dir / "x.json").find("\"b\""));
}

TEST(JsonFile, SyntaxErrorNamesFileAndLine) {
  testing::ScratchDir dir;
  testing::write_text(dir / "bad.json", "{\n  \"a\": 1,\n  \"b\": ]\n}\n");
  try {
    read_json_file(dir / "bad.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              (dir / "bad.json").string() + ": invalid JSON at line 3, column 8");
  }
}

TEST(JsonFile, NumberBeyondDoubleNamesFileAndKey) {
  testing::ScratchDir dir;
  testing::write_text(dir / "g.json", "{\"grasps\": [{\"depth\": 1e400}]}");
  try {
    read_json_file(dir / "g.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "g.json").string() +
                                         ": the number '1e400' at key 'grasps.depth' is beyond "
                                         "the range of a double");
  }
}

TEST(JsonFile, SchemaIsAStringOfTheKind) {
  EXPECT_TRUE(has_schema({{"schema", "a/1"}}, "a/1"));
  EXPECT_FALSE(has_schema({{"schema", 1}}, "a/1"));
  EXPECT_FALSE(has_schema(nlohmann::json::array(), "a/1"));
}

}  // namespace
}  // namespace graspscope
