// Config and Settings: a TOML file and --set overrides, checked against a schema declared once next
// to the params it fills; errors name the file and line (or the --set string), the key, the value
// and what was expected.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "arbiter/arbiter.hpp"
#include "harness/experiments.hpp"
#include "util/config.hpp"
#include "util/error.hpp"

namespace sa {
namespace {

std::string write_temp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path, std::ios::binary) << text;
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

// A params struct with one key of every kind.
struct Params {
  double psi = 0.25;
  int reps = 1;
  bool on = true;
  std::string name = "x";
  std::string mode = "a";
  std::vector<double> w{1, 2, 3};
  std::vector<std::string> order{"red"};
  std::optional<double> standoff;
  std::map<std::string, Value> opts;
};

void keys(KeyVisitor& v, Params& p) {
  v.number(p.psi, {"task.psi", "rad", "cone half-angle"}, Range{0, 1.5, true});
  v.integer(p.reps, {"run.repetitions", "1", "repetitions"}, Range{1, 100});
  v.flag(p.on, {"render.enabled", "", "render"});
  v.text(p.name, {"scene", "", "scene"});
  v.choice(p.mode, {"mode", "", "mode"}, {"a", "b"});
  v.numbers(p.w, {"task.omega", "1", "weights"}, kNonNegative, 3);
  v.texts(p.order, {"task.order", "", "colours"});
  v.number(p.standoff, {"task.standoff", "m", "standoff"}, kPositive, "the scene's spray_standoff");
  v.options(p.opts, {"ipopt", "", "options"}, [](const std::string& name, const Value& val) -> std::string {
    if (name != "max_iter") return "not an option";
    return std::holds_alternative<std::int64_t>(val) ? "" : "expected an integer";
  });
}

Schema schema() {
  Schema s;
  s.add([](KeyVisitor& v) {
    Params p;
    keys(v, p);
  });
  s.rename("grasp.mode", "mode");
  return s;
}

Params read(const Settings& s) {
  Params p;
  s.read([&](KeyVisitor& v) { keys(v, p); });
  return p;
}

TEST(Config, ReadsValuesAndDefaultsThroughTheSchema) {
  const Schema sc = schema();
  Config c = Config::load(write_temp("sa_cfg1.toml", "mode = \"b\"\n[task]\npsi = 0.3\nomega = [4, 5.5, 6]\n"));
  c.set("task.order=[\"blue\", \"red\"]");
  const Settings s(sc, c, "test");
  const Params p = read(s);
  EXPECT_DOUBLE_EQ(p.psi, 0.3);
  EXPECT_EQ(p.mode, "b");
  EXPECT_EQ(p.reps, 1);  // the default
  EXPECT_EQ(p.w, (std::vector<double>{4, 5.5, 6}));
  EXPECT_EQ(p.order, (std::vector<std::string>{"blue", "red"}));
  EXPECT_FALSE(p.standoff.has_value());  // its value comes from elsewhere
  EXPECT_EQ(s.origin("task.psi").substr(s.origin("task.psi").size() - 2), ":3");
  EXPECT_EQ(s.origin("task.order"), "--set task.order=[\"blue\", \"red\"]");
  EXPECT_EQ(s.origin("run.repetitions"), "default");
  EXPECT_EQ(s.effective()["task"]["omega"][1].get<double>(), 5.5);
  EXPECT_EQ(s.effective()["run"]["repetitions"].get<int>(), 1);
}

// Issue 16: quoted dotted keys count as the dotted key, at the top level and inside a table.
TEST(Config, QuotedDottedKeysAreTheDottedKey) {
  const Schema sc = schema();
  const Params top = read(Settings(sc, Config::load(write_temp("sa_cfgq.toml", "\"task.psi\" = 0.5\n")), "test"));
  EXPECT_DOUBLE_EQ(top.psi, 0.5);
  const Params in = read(Settings(sc, Config::load(write_temp("sa_cfgq2.toml", "[task]\n\"psi\" = 0.6\n")), "test"));
  EXPECT_DOUBLE_EQ(in.psi, 0.6);
  // And they are range-checked like any other.
  const std::string bad = write_temp("sa_cfgq3.toml", "[task]\n\"rho.look_at\" = -1\n\"psi\" = 0\n");
  const std::string msg = error_of([&] { (void)Settings(sc, Config::load(bad), "test"); });
  EXPECT_NE(msg.find(bad + ":3: key 'task.psi': value 0 is out of range"), std::string::npos) << msg;
  EXPECT_NE(msg.find(bad + ":2: unknown key 'task.rho.look_at'"), std::string::npos) << msg;
  // The same key twice, once quoted: an error that names both places.
  const std::string twice = write_temp("sa_cfgq4.toml", "\"task.psi\" = 0.5\n[task]\npsi = 0.4\n");
  EXPECT_NE(error_of([&] { Config::load(twice); }).find("'task.psi' is given twice"), std::string::npos);
}

TEST(Config, UnknownKeysSuggestKnownOnesAndRenamedKeysNameTheNewOne) {
  const Schema sc = schema();
  Config c;
  c.set("task.pis=0.3");
  c.set("spray.psi=0.3");
  c.set("grasp.mode=\"a\"");
  const std::string msg = error_of([&] { (void)Settings(sc, c, "test"); });
  EXPECT_NE(msg.find("--set task.pis=0.3: unknown key 'task.pis' (did you mean task.psi?)"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown key 'spray.psi' (did you mean task.psi?)"), std::string::npos) << msg;
  EXPECT_NE(msg.find("--set grasp.mode=\"a\": key 'grasp.mode' was renamed to 'mode'"), std::string::npos) << msg;
  // A key of another experiment is named as one.
  Schema other;
  other.add([](KeyVisitor& v) {
    double x = 1;
    v.number(x, {"deposition.flow", "m^3/s", "flow"}, kPositive);
  });
  Schema mine = schema();
  mine.add_foreign(other, "spray");
  Config f;
  f.set("deposition.flow=1");
  EXPECT_NE(error_of([&] {
              (void)Settings(mine, f, "grasp");
            }).find("unknown key 'deposition.flow' (a key of spray, not of grasp)"),
            std::string::npos);
}

TEST(Config, WrongTypesAndRangesNameOriginKeyValueAndExpectation) {
  const Schema sc = schema();
  const std::string path = write_temp(
      "sa_cfg4.toml",
      "scene = 3\n[task]\npsi = nan\nomega = [1, -2, 3]\n[run]\nrepetitions = 1.5\n[render]\nenabled = \"yes\"\n");
  const std::string msg = error_of([&] { (void)Settings(sc, Config::load(path), "test"); });
  EXPECT_NE(msg.find(path + ":1: key 'scene': expected a string, got integer 3"), std::string::npos) << msg;
  EXPECT_NE(msg.find(path + ":3: key 'task.psi': value nan is out of range: expected a finite number > 0 and <= 1.5"),
            std::string::npos)
      << msg;
  EXPECT_NE(msg.find(path + ":4: key 'task.omega': element -2.0 is out of range"), std::string::npos) << msg;
  EXPECT_NE(msg.find(path + ":6: key 'run.repetitions': expected an integer >= 1 and <= 100, got floating-point 1.5"),
            std::string::npos)
      << msg;
  EXPECT_NE(msg.find(path + ":8: key 'render.enabled': expected true or false, got string \"yes\""), std::string::npos)
      << msg;
  Config c;
  c.set("mode=c");
  c.set("run.repetitions=3000000000");
  const std::string m2 = error_of([&] { (void)Settings(sc, c, "test"); });
  EXPECT_NE(m2.find("key 'mode': expected one of a, b, got string \"c\""), std::string::npos) << m2;
  EXPECT_NE(m2.find("key 'run.repetitions': value 3000000000 is out of range"), std::string::npos) << m2;
}

// Issue 16: an inline table given by --set is blamed on that --set string, never on "default".
TEST(Config, AnInlineTableSetNamesTheSetString) {
  const Schema sc = schema();
  Config c;
  c.set("task={psi=0}");
  const std::string msg = error_of([&] { (void)Settings(sc, c, "test"); });
  EXPECT_NE(msg.find("--set task={psi=0}: key 'task.psi': value 0 is out of range"), std::string::npos) << msg;
  c.set("task.psi=0");  // the same value again: one value
  EXPECT_NE(error_of([&] {
              c.set("task.psi=0.2");
            }).find("--set task.psi=0.2 and --set task.psi=0 give the key 'task.psi' two values: give it once"),
            std::string::npos);
}

// Two --set of one key: one value given twice is one value; two values are refused (the last won in
// silence), and so is a table that drops a key another --set gave. A config file's value is what
// --set overrides.
TEST(Config, TwoSetsOfOneKeyWithTwoValuesAreRefused) {
  Config c;
  c.set("task.psi=0.2");
  c.set("task.psi=0.2");
  EXPECT_NE(error_of([&] {
              c.set("task.psi=0.3");
            }).find("--set task.psi=0.3 and --set task.psi=0.2 give the key 'task.psi' two values: give it once"),
            std::string::npos);
  c.set("task.standoff=0.3");
  EXPECT_NE(error_of([&] {
              c.set("task={psi=0.2}");
            }).find("--set task={psi=0.2} replaces the key 'task.standoff' that --set task.standoff=0.3 gives"),
            std::string::npos);
  Config f;
  f.put("task.psi", 0.25, "cfg.toml:2");
  f.set("task.psi=0.3");
  EXPECT_EQ(std::get<double>(f.entries().at("task.psi").value), 0.3);
}

TEST(Config, ResolvedValuesAreCheckedLikeGivenOnes) {
  const Schema sc = schema();
  Settings s(sc, Config(), "test");
  EXPECT_NE(error_of([&] {
              s.resolve("task.standoff", -0.28, "scene 'x.xml': numeric spray_standoff");
            }).find("scene 'x.xml': numeric spray_standoff: key 'task.standoff': value -0.28 is out of range"),
            std::string::npos);
  EXPECT_NE(error_of([&] { s.resolve("task.standoff", std::nan(""), "scene"); }).find("out of range"),
            std::string::npos);
  s.resolve("task.standoff", 0.28, "scene 'x.xml'");
  EXPECT_DOUBLE_EQ(read(s).standoff.value(), 0.28);
  EXPECT_EQ(s.origin("task.standoff"), "scene 'x.xml'");
  // A given value wins over the scene's.
  Config c;
  c.set("task.standoff=0.3");
  Settings g(sc, c, "test");
  g.resolve("task.standoff", 0.28, "scene");
  EXPECT_DOUBLE_EQ(read(g).standoff.value(), 0.3);
}

TEST(Config, OptionSectionsAreCheckedByTheirOwner) {
  const Schema sc = schema();
  Config c;
  c.set("ipopt.max_iter=50");
  EXPECT_EQ(std::get<std::int64_t>(read(Settings(sc, c, "test")).opts.at("max_iter")), 50);
  c.set("ipopt.bogus=1");
  EXPECT_NE(
      error_of([&] { (void)Settings(sc, c, "test"); }).find("--set ipopt.bogus=1: key 'ipopt.bogus': not an option"),
      std::string::npos);
}

TEST(Config, AByteOrderMarkIsSkipped) {
  const Schema sc = schema();
  const Params p =
      read(Settings(sc, Config::load(write_temp("sa_cfgbom.toml", "\xEF\xBB\xBFtask.psi = 0.7\n")), "test"));
  EXPECT_DOUBLE_EQ(p.psi, 0.7);
}

// The listing is a config file: loaded back it gives every default.
TEST(Config, TheSchemaListingLoadsBackAsTheDefaults) {
  const Schema sc = schema();
  const std::string toml = schema_toml(sc, "test");
  EXPECT_NE(toml.find("task.psi = 0.25"), std::string::npos) << toml;
  EXPECT_NE(toml.find("# task.standoff = ..."), std::string::npos) << toml;
  EXPECT_NE(toml.find("the scene's spray_standoff"), std::string::npos) << toml;
  const Settings s(sc, Config::load(write_temp("sa_cfgls.toml", toml)), "test");
  EXPECT_EQ(s.effective(), Settings(sc, Config(), "test").effective());
  const nlohmann::json j = schema_json(sc);
  EXPECT_EQ(j["keys"][0]["key"], "task.psi");
  EXPECT_EQ(j["keys"][0]["unit"], "rad");
  EXPECT_EQ(j["renamed"]["grasp.mode"], "mode");
}

// What a run was given (a command log records it, a replay takes it back): the given keys only,
// and each converts back to the value it was, exactly.
TEST(Config, TheGivenKeysRoundTripThroughJson) {
  Config c;
  c.set("task.objects=1");
  c.set("mode=\"modulation\"");
  c.set("run.dt=0.1");
  c.set("task.order=[\"red\"]");
  const Settings s = experiment_settings("grasp", c);
  const nlohmann::json g = s.given();
  EXPECT_EQ(g.size(), 4u) << g.dump();
  Config back;
  for (auto it = g.begin(); it != g.end(); ++it) back.put(it.key(), value_from_json(*it, "test"), "test");
  EXPECT_EQ(experiment_settings("grasp", back).effective(), s.effective());
  EXPECT_EQ(std::get<double>(value_from_json(nlohmann::json(0.1), "x")), 0.1);
  EXPECT_THROW(value_from_json(nlohmann::json::parse("[1, \"a\"]"), "x"), InputError);
  EXPECT_THROW(value_from_json(nlohmann::json::object(), "x"), InputError);
}

// Every experiment's schema has a meaning and a default (or where it comes from) for each key, and
// its listing loads back.
TEST(Config, ExperimentSchemasAreComplete) {
  for (const std::string& e : experiment_names()) {
    const Schema& sc = experiment_schema_of(e);
    EXPECT_GT(sc.keys().size(), 30u) << e;
    for (const KeySpec& k : sc.keys()) {
      EXPECT_FALSE(k.meaning.empty()) << e << ": " << k.name;
      EXPECT_TRUE(k.fallback || !k.from.empty() || k.type == KeySpec::Type::Options) << e << ": " << k.name;
    }
    const std::string path = write_temp("sa_cfg_" + e + ".toml", schema_toml(sc, e));
    EXPECT_EQ(experiment_settings(e, Config::load(path)).effective(), experiment_settings(e, Config()).effective())
        << e;
  }
}

// A run's method (metrics.json "method"): the mode and its arbiter's declared variant keys'
// resolved values, the experiment's defaults included; a mode without a variant is its name.
TEST(Config, TheMethodIsTheModeAndItsVariantsResolvedValues) {
  const auto method = [](const std::string& e, const std::vector<std::string>& sets) {
    Config c;
    for (const std::string& a : sets) c.set(a);
    return arbiter_method(experiment_settings(e, c));
  };
  EXPECT_EQ(method("spray", {"mode=\"direct\""}), "direct");
  EXPECT_EQ(method("spray", {"mode=\"constraint\""}), "constraint");
  EXPECT_EQ(method("spray", {"mode=\"modulation\""}), "modulation (constant beta)");
  EXPECT_EQ(method("grasp", {"mode=\"modulation\""}), "modulation (kernel beta)");  // grasping's default beta
  EXPECT_EQ(method("spray", {"mode=\"modulation\"", "modulation.beta=\"kernel\""}), "modulation (kernel beta)");
  EXPECT_EQ(method("grasp", {"mode=\"blending\""}), "blending (margin)");
  EXPECT_EQ(method("spray", {"mode=\"blending\"", "blending.arbitration=\"timid\""}), "blending (timid)");
  // A key the mode does not declare (g_A's evaluation: the same result) names no variant.
  EXPECT_EQ(method("spray", {"mode=\"modulation\"", "modulation.eval=\"direct\""}), "modulation (constant beta)");
}

// The strength a trade-off front is ordered by: the magnitude of the arbiter's strength key as
// resolved, 0 for a mode without one, an experiment without the key or a key left unset.
TEST(Config, TheStrengthIsTheMagnitudeOfTheArbitersStrengthKey) {
  const auto strength = [](const std::string& e, const std::vector<std::string>& sets) {
    Config c;
    for (const std::string& a : sets) c.set(a);
    return arbiter_strength(experiment_settings(e, c));
  };
  EXPECT_EQ(strength("spray", {"mode=\"direct\"", "task.avoid_radius=0.05"}), 0.0);
  EXPECT_EQ(strength("spray", {"mode=\"constraint\"", "task.avoid_radius=0.05"}), 0.05);
  EXPECT_EQ(strength("spray", {"mode=\"modulation\"", "modulation.beta_0=-2e-4"}), 2e-4);  // its magnitude
  EXPECT_EQ(strength("spray", {"mode=\"blending\"", "blending.alpha_max=0.3"}), 0.3);
  EXPECT_EQ(strength("spray", {"mode=\"blending\""}), 0.0);  // alpha_max left to the variant's default
  EXPECT_EQ(strength("grasp", {"mode=\"hindsight\""}), 0.0);
}

// Regressions found by tests/fuzz/fuzz_config (their inputs are in tests/fuzz/corpus/config/crash-*).
TEST(Config, SetRejectsInvalidUtf8AndSeveralValues) {
  // shown as \x9f (text_cut: a byte that is no UTF-8 never reaches the terminal raw)
  Config c;  // a bare word with an invalid byte made the effective config (metrics.json) unwritable
  EXPECT_NE(error_of([&] { c.set("x.y=\x9fw\""); }).find("--set 'x.y=\\x9fw\"': the value is not valid UTF-8"),
            std::string::npos);
  EXPECT_NE(error_of([&] { c.set("x=\xc0\xaf"); }).find("not valid UTF-8"), std::string::npos);  // overlong '/'
  EXPECT_NE(error_of([&] { c.set("x=1\nw = 2"); }).find("expected a single value"), std::string::npos);
  c.set("name=caf\xc3\xa9");  // a valid bare UTF-8 word stays a string
  EXPECT_EQ(std::get<std::string>(c.entries().at("name").value), "caf\xc3\xa9");
  // A number past a double's range is named as such, with its key (not read as a bare string).
  EXPECT_NE(error_of([&] { c.set("s=1e400"); }).find("key 's': the number 1e400 is out of range for a double"),
            std::string::npos);
  c.set("s=\"1e400\"");  // quoted, it is the string
  EXPECT_EQ(std::get<std::string>(c.entries().at("s").value), "1e400");
}

// toml++ 3.3.0 reaches __builtin_unreachable on non-ASCII text outside strings and comments
// (upstream #190, #295): such a document is refused before parsing; strings and comments keep it.
TEST(Config, NonAsciiOutsideStringsIsASyntaxErrorNotUndefinedBehaviour) {
  Config ok =
      Config::load(write_temp("sa_cfg7.toml", "# caf\xc3\xa9\na = \"caf\xc3\xa9\" # \xc2\xb0\nb = '''\xc3\xa9'''\n"));
  EXPECT_EQ(std::get<std::string>(ok.entries().at("a").value), "caf\xc3\xa9");
  EXPECT_EQ(std::get<std::string>(ok.entries().at("b").value), "\xc3\xa9");
  const std::string deg = write_temp("sa_cfg8.toml", "a = 1\npsi = 0.25 \xc2\xb0\n");
  EXPECT_NE(error_of([&] {
              Config::load(deg);
            }).find(deg + ":2: TOML syntax error: a non-ASCII character outside a string or comment"),
            std::string::npos);
  const std::string cont = write_temp("sa_cfg9.toml", "s = \"\"\"\\\n\xc2\xa7\"\"\"\n");  // line-ending backslash
  EXPECT_NE(error_of([&] { Config::load(cont); }).find(cont + ":2: TOML syntax error"), std::string::npos);
}

// Found by fuzzing (corpus crash-toml-unreachable-glued-string, -glued-brace): a string glued to
// the token before it in a value, a = 1."§", or behind a brace glued to one, a = 1at{b."§"} (or
// a = 1at{b.[["§"], corpus crash-toml-unreachable-glued-bracket), sent
// toml++ into the same bug; valid strings, keys, tables and arrays still load.
TEST(Config, NonAsciiInAStringGluedToAValueIsASyntaxError) {
  for (const char* bad : {"a = 1.\"\xc2\xa7\"\n", "a = 0x'\xc2\xa7'\n", "a = [1, 2e\"\xc2\xa7\"]\n",
                          "a = {b = 1_\"\"\"\xc2\xa7\"\"\"}\n", "a = 1at{uesk.\"\xc2\xa7\"\n", "a = 1 \"\xc2\xa7\"\n",
                          "a = [1x[\"\xc2\xa7\"]]\n", "a\"\xc2\xa7\" = 1\n", "a = 1at{uesk.[[\"\xc2\xa7\"\n"}) {
    const std::string path = write_temp("sa_cfg10.toml", std::string("x = 1\n") + bad);
    EXPECT_NE(error_of([&] { Config::load(path); }).find(path + ":2: TOML syntax error"), std::string::npos) << bad;
  }
  Config ok = Config::load(write_temp("sa_cfg11.toml",
                                      "a = [\"\xc3\xa9\"] # \xc2\xb0\nt = {b = \"\xc3\xa9\", c.\"\xc3\xa9\" = 2}\n"
                                      "k.\"\xc3\xa9\" = 3\nm = [ # \xc2\xb0\n  \"\xc3\xa9\",\n  \"\xc3\xa9\"]\n"
                                      "[s.\"\xc3\xa9\"]\nv = 4\n[\"\xc3\xa9\".r]\nw = 5\n"));
  EXPECT_EQ(std::get<std::string>(ok.entries().at("t.b").value), "\xc3\xa9");
  EXPECT_EQ(std::get<std::int64_t>(ok.entries().at("k.\xc3\xa9").value), 3);
  EXPECT_EQ(std::get<std::int64_t>(ok.entries().at("s.\xc3\xa9.v").value), 4);
  EXPECT_EQ(std::get<std::int64_t>(ok.entries().at("\xc3\xa9.r.w").value), 5);
}

TEST(Config, ValuesConfigsDoNotUseAreRefused) {
  for (const char* bad : {"a = 1979-05-27\n", "a = [1, \"x\"]\n", "a = [[1, 2]]\n", "[[a]]\nb = 1\n"}) {
    const std::string path = write_temp("sa_cfg12.toml", bad);
    EXPECT_NE(error_of([&] { Config::load(path); }).find(path + ":1: key 'a'"), std::string::npos) << bad;
  }
}

TEST(Config, SyntaxErrorNamesLine) {
  const std::string path = write_temp("sa_cfg5.toml", "a = 1\nb = = 2\n");
  EXPECT_NE(error_of([&] { Config::load(path); }).find(path + ":2: TOML syntax error"), std::string::npos);
}

// toml++ quotes a number out of range without its sign and underscores: it is shown as written,
// with the key it was given to (in a table, an inline table, a multi-line array).
TEST(Config, ANumberOutOfRangeIsShownAsWrittenWithItsKey) {
  const auto err = [](const std::string& name, const std::string& text) {
    const std::string path = write_temp(name, text);
    return error_of([&] { Config::load(path); });
  };
  EXPECT_NE(
      err("sa_cfg_r1.toml", "[task]\npsi = -1e999\n").find(":2: key 'task.psi': the number -1e999 is out of range"),
      std::string::npos);
  EXPECT_NE(err("sa_cfg_r2.toml", "task = {psi = -1_0e999}\n").find(":1: key 'task.psi': the number -1_0e999 is"),
            std::string::npos);
  EXPECT_NE(
      err("sa_cfg_r3.toml", "[operator]\nstart = [0,\n  +1e999]\n").find(":3: key 'operator.start': the number +1e999"),
      std::string::npos);
  EXPECT_NE(err("sa_cfg_r4.toml", "run.trials = -99999999999999999999\n").find("key 'run.trials': the integer -9999"),
            std::string::npos);
}

// An error message shows a user's text with its control characters and the bytes that are no
// UTF-8 as \xNN, and well-formed UTF-8 as it is (util/error.hpp text_cut); valid_utf8 agrees.
TEST(Config, ErrorTextEscapesBytesThatAreNoUtf8) {
  EXPECT_EQ(text_cut("a\xff\xc3\xa9\n\xe2\x82"), "a\\xff\xc3\xa9\\x0a\\xe2\\x82");  // é kept; a cut sequence escaped
  EXPECT_EQ(text_cut("\xf0\x9f\x99\x82 ok"), "\xf0\x9f\x99\x82 ok");
  EXPECT_EQ(text_cut("\xc0\xaf"), "\\xc0\\xaf");  // an overlong '/'
  EXPECT_TRUE(valid_utf8("\xc3\xa9\xf0\x9f\x99\x82"));
  EXPECT_FALSE(valid_utf8("\xc0\xaf"));
  EXPECT_FALSE(valid_utf8("\xed\xa0\x80"));  // a surrogate
  EXPECT_FALSE(valid_utf8("\xe2\x82"));
}

TEST(Config, MalformedSet) {
  Config c;
  EXPECT_NE(error_of([&] { c.set("novalue"); }).find("expected key=value"), std::string::npos);
  EXPECT_NE(error_of([&] { c.set("a..b=1"); }).find("expected key=value"), std::string::npos);
  EXPECT_NE(error_of([&] { c.set("a="); }).find("value is empty"), std::string::npos);
}

}  // namespace
}  // namespace sa
