// Config: typed reads with defaults, --set overrides, and errors that name file, line and key.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "util/config.hpp"
#include "util/error.hpp"

namespace sa {
namespace {

std::string write_temp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << text;
  return path.string();
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Config, ReadsValuesAndDefaults) {
  Config c = Config::load(write_temp("sa_cfg1.toml", "[spray]\npsi = 0.3\nmode = \"modulation\"\nn = 4\n"));
  EXPECT_DOUBLE_EQ(c.get("spray.psi", 1.0, kPositive), 0.3);
  EXPECT_EQ(c.get("spray.mode", "direct"), "modulation");
  EXPECT_EQ(c.get("spray.n", 1), 4);
  EXPECT_DOUBLE_EQ(c.get("spray.n", 1.0), 4.0);  // an integer is a valid number
  EXPECT_DOUBLE_EQ(c.get("spray.absent", 2.5), 2.5);
  EXPECT_NO_THROW(c.finish());
  EXPECT_DOUBLE_EQ(c.used()["spray"]["absent"].get<double>(), 2.5);
}

TEST(Config, SetOverridesAndCreatesKeys) {
  Config c = Config::load(write_temp("sa_cfg2.toml", "[a]\nx = 1.0\n"));
  c.set("a.x=2");
  c.set("a.b.name=hello");  // a bare word is a string
  c.set("a.list=[1, 2.5]");
  EXPECT_DOUBLE_EQ(c.get("a.x", 0.0), 2.0);
  EXPECT_EQ(c.get("a.b.name", ""), "hello");
  EXPECT_EQ(c.get("a.list", std::vector<double>{}), (std::vector<double>{1, 2.5}));
  EXPECT_EQ(c.origin("a.x"), "--set a.x=2");
}

TEST(Config, UnknownKeyNamesFileLineAndKey) {
  const std::string path = write_temp("sa_cfg3.toml", "[spray]\npsi = 0.3\nstandof = 0.2\n");
  Config c = Config::load(path);
  c.get("spray.psi", 1.0);
  const std::string msg = error_of([&] { c.finish(); });
  EXPECT_NE(msg.find(path + ":3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown key 'spray.standof'"), std::string::npos) << msg;
}

TEST(Config, UnknownSetKeyIsReported) {
  Config c;
  c.set("spray.nope=1");
  EXPECT_NE(error_of([&] { c.finish(); }).find("--set spray.nope=1: unknown key 'spray.nope'"),
            std::string::npos);
}

TEST(Config, WrongTypeAndRange) {
  Config c = Config::load(write_temp("sa_cfg4.toml", "w = \"big\"\nr = -1.0\nn = 1.5\nz = nan\n"));
  EXPECT_NE(error_of([&] { c.get("w", 1.0); }).find("key 'w': expected a finite number, got string"),
            std::string::npos);
  EXPECT_NE(error_of([&] { c.get("r", 1.0, kPositive); }).find("value -1 is out of range: expected a positive number"),
            std::string::npos);
  EXPECT_NE(error_of([&] { c.get("n", 1); }).find("expected an integer"), std::string::npos);
  EXPECT_NE(error_of([&] { c.get("z", 1.0); }).find("out of range"), std::string::npos);
  EXPECT_NE(error_of([&] { c.get("w", std::string("a"), {"a", "b"}); }).find("'big' is not one of: a, b"),
            std::string::npos);
}

// Issue 8: a type error shows the bad value, and a --set that made a value into a table is named
// (it was reported as "default").
TEST(Config, TypeErrorsShowTheValueAndTheSetString) {
  Config c = Config::load(write_temp("sa_cfg6.toml", "r = \"many\"\nb = 1\n"));
  EXPECT_NE(error_of([&] { c.get("r", 1); }).find(":1: key 'r': expected an integer, got string 'many'"),
            std::string::npos);
  EXPECT_NE(error_of([&] { c.get("b", true); }).find(":2: key 'b': expected true or false, got integer 1"),
            std::string::npos);
  c.set("task.psi.x=3");
  EXPECT_NE(error_of([&] { c.get("task.psi", 1.0); }).find("--set task.psi.x=3: key 'task.psi'"), std::string::npos)
      << error_of([&] { c.get("task.psi", 1.0); });
  c.set("s=1e400");  // not a TOML number: taken as a bare string, and shown
  EXPECT_NE(error_of([&] { c.get("s", 1.0); }).find("got string '1e400'"), std::string::npos);
}

// Regressions found by tests/fuzz/fuzz_config (their inputs are in tests/fuzz/corpus/config/crash-*).
TEST(Config, ValueAndTableReadsOfOneKeyDoNotThrowFromTheRecord) {
  Config c;  // "a" read as a value, then "a.b" (and a section): nlohmann threw type_error
  EXPECT_EQ(c.get("a", 0.5), 0.5);
  EXPECT_EQ(c.get("a.b", 2), 2);
  EXPECT_TRUE(c.section("a").empty());
  c.get("v", std::vector<double>{1, 2});
  EXPECT_EQ(c.get("v.w", 3.0), 3.0);
  EXPECT_NO_THROW(c.used().dump());
}

TEST(Config, SetRejectsInvalidUtf8AndSeveralValues) {
  Config c;  // a bare word with an invalid byte made used().dump() (metrics.json) throw
  EXPECT_NE(error_of([&] { c.set("x.y=\x9fw\""); }).find("--set 'x.y=\x9fw\"': the value is not valid UTF-8"),
            std::string::npos);
  EXPECT_NE(error_of([&] { c.set("x=\xc0\xaf"); }).find("not valid UTF-8"), std::string::npos);  // overlong '/'
  EXPECT_NE(error_of([&] { c.set("x=1\nw = 2"); }).find("expected a single value"), std::string::npos);
  c.set("name=caf\xc3\xa9");  // a valid bare UTF-8 word stays a string
  EXPECT_EQ(c.get("name", ""), "caf\xc3\xa9");
  EXPECT_NO_THROW(c.used().dump());
}

// toml++ 3.3.0 reaches __builtin_unreachable on non-ASCII text outside strings and comments
// (upstream #190, #295): such a document is refused before parsing; strings and comments keep it.
TEST(Config, NonAsciiOutsideStringsIsASyntaxErrorNotUndefinedBehaviour) {
  Config ok = Config::load(write_temp("sa_cfg7.toml", "# caf\xc3\xa9\na = \"caf\xc3\xa9\" # \xc2\xb0\nb = '''\xc3\xa9'''\n"));
  EXPECT_EQ(ok.get("a", ""), "caf\xc3\xa9");
  EXPECT_EQ(ok.get("b", ""), "\xc3\xa9");
  const std::string deg = write_temp("sa_cfg8.toml", "a = 1\npsi = 0.25 \xc2\xb0\n");
  EXPECT_NE(error_of([&] { Config::load(deg); })
                .find(deg + ":2: TOML syntax error: a non-ASCII character outside a string or comment"),
            std::string::npos);
  const std::string cont = write_temp("sa_cfg9.toml", "s = \"\"\"\\\n\xc2\xa7\"\"\"\n");  // line-ending backslash
  EXPECT_NE(error_of([&] { Config::load(cont); }).find(cont + ":2: TOML syntax error"), std::string::npos);
  Config c;
  c.set("name=\xc2\xb0""C");  // not TOML: a bare word, as any other
  EXPECT_EQ(c.get("name", ""), "\xc2\xb0""C");
}

// Found by fuzzing (corpus crash-toml-unreachable-glued-string): a string glued to the token before
// it in a value, a = 1."§", sent toml++ into the same bug; valid strings, keys and arrays still load.
TEST(Config, NonAsciiInAStringGluedToAValueIsASyntaxError) {
  for (const char* bad : {"a = 1.\"\xc2\xa7\"\n", "a = 0x'\xc2\xa7'\n", "a = [1, 2e\"\xc2\xa7\"]\n",
                          "a = {b = 1_\"\"\"\xc2\xa7\"\"\"}\n"}) {
    const std::string path = write_temp("sa_cfg10.toml", std::string("x = 1\n") + bad);
    EXPECT_NE(error_of([&] { Config::load(path); }).find(path + ":2: TOML syntax error"), std::string::npos) << bad;
  }
  Config ok = Config::load(write_temp("sa_cfg11.toml",
                                      "a = [1, \"\xc3\xa9\", [\"\xc3\xa9\"]] # \xc2\xb0\nt = {b = \"\xc3\xa9\", c.\"\xc3\xa9\" = 2}\n"
                                      "k.\"\xc3\xa9\" = 3\n[s.\"\xc3\xa9\"]\nv = 4\n"));
  EXPECT_EQ(ok.get("t.b", ""), "\xc3\xa9");
  EXPECT_EQ(ok.get("k.\xc3\xa9", 0), 3);
  EXPECT_EQ(ok.get("s.\xc3\xa9.v", 0), 4);
}

TEST(Config, SyntaxErrorNamesLine) {
  const std::string path = write_temp("sa_cfg5.toml", "a = 1\nb = = 2\n");
  EXPECT_NE(error_of([&] { Config::load(path); }).find(path + ":2: TOML syntax error"), std::string::npos);
}

TEST(Config, MalformedSet) {
  Config c;
  EXPECT_NE(error_of([&] { c.set("novalue"); }).find("expected key=value"), std::string::npos);
  EXPECT_NE(error_of([&] { c.set("a..b=1"); }).find("expected key=value"), std::string::npos);
  EXPECT_NE(error_of([&] { c.set("a="); }).find("value is empty"), std::string::npos);
  c.set("a=1");
  EXPECT_NE(error_of([&] { c.set("a.b=1"); }).find("'a' is a value, not a table"), std::string::npos);
}

TEST(Config, SectionPassesOptionsThrough) {
  Config c;
  c.set("ipopt.derivative_test=first-order");
  c.set("ipopt.max_iter=50");
  const auto s = c.section("ipopt");
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s.at("max_iter").value<int64_t>(), 50);
  EXPECT_NO_THROW(c.finish());
}

}  // namespace
}  // namespace sa
