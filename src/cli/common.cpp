#include "cli/common.hpp"

#include <algorithm>
#include <charconv>
#include <filesystem>

#include "util/error.hpp"
#include "util/keys.hpp"
#include "util/output_dir.hpp"

namespace sa {

namespace {

class HelpFormatter : public CLI::Formatter {
 public:
  std::string make_option_name(const CLI::Option* o, bool positional) const override {
    if (positional) return o->get_name(true, false);
    std::vector<std::string> names;
    for (const std::string& s : o->get_snames()) names.push_back("-" + s);
    for (const std::string& l : o->get_lnames()) names.push_back("--" + l);
    return join(names, ",");
  }
  std::string make_option_opts(const CLI::Option* o) const override {
    std::string out;
    if (o->get_type_size() != 0) {
      out += " " + value_name(o->get_type_name());
      if (!o->get_default_str().empty()) out += "=" + o->get_default_str();
      if (o->get_expected_max() == CLI::detail::expected_max_vector_size) out += " ...";
    }
    if (o->get_required()) out += " REQUIRED";
    if (!o->get_excludes().empty()) {
      out += " (not with";
      for (const CLI::Option* x : o->get_excludes()) out += " " + x->get_name();
      out += ")";
    }
    return out;
  }

 private:
  // CLI11 joins the type and each validator's name with ':' ("TEXT:FILE:FILE", "INT:INT in [1 - 9]"):
  // the most specific part once.
  static std::string value_name(const std::string& full) {
    std::vector<std::string> parts;
    std::size_t b = 0;
    // ':' inside a choice list or a range is part of it.
    for (std::size_t i = 0, depth = 0; i <= full.size(); ++i) {
      if (i < full.size() && (full[i] == '{' || full[i] == '[')) ++depth;
      if (i < full.size() && (full[i] == '}' || full[i] == ']') && depth > 0) --depth;
      if (i == full.size() || (full[i] == ':' && depth == 0)) {
        std::string part = full.substr(b, i - b);
        if (!part.empty() && std::find(parts.begin(), parts.end(), part) == parts.end()) parts.push_back(part);
        b = i + 1;
      }
    }
    std::vector<std::string> kept;
    for (std::size_t i = 0; i < parts.size(); ++i) {
      const bool refined = i + 1 < parts.size() && (parts[i] == "TEXT" || parts[i + 1].rfind(parts[i], 0) == 0);
      if (!refined) kept.push_back(parts[i]);
    }
    return join(kept, ":");
  }
};

}  // namespace

std::shared_ptr<CLI::Formatter> help_formatter() {
  auto f = std::make_shared<HelpFormatter>();
  f->column_width(32);
  return f;
}

void add_run_options(CLI::App* cmd, RunOptions& o, const std::string& out_help, bool with_seed, bool out_optional) {
  cmd->add_option("--config", o.config, "TOML config file")->check(path_arg(false))->check(regular_file_arg());
  cmd->add_option(
         "--set", o.sets,
         "Override a config key: --set dotted.key=value (repeatable; sabench config lists every key with its default)")
      ->type_name("KEY=VALUE");
  CLI::Option* out = cmd->add_option("--out", o.out, out_help)->check(path_arg(true));
  if (!out_optional) out->required();
  if (with_seed)
    cmd->add_option_function<std::string>(
           "--seed", [&o](const std::string& s) { o.seed = seed_parse(s); }, "Random seed, 0 to 2^64 - 1 (default 1)")
        ->type_name("INT");
}

void add_view_options(CLI::App* cmd, RunView& v) {
  cmd->add_option("--video", v.video,
                  "Record a video of the (first) episode, 25 frames per simulated second (ffmpeg): a bare file "
                  "name goes into --out")
      ->check(path_arg(true));
  cmd->add_flag(
      "--quiet", [&v](std::int64_t) { v.progress = false; }, "No progress on stderr");
}

Config load_config(const RunOptions& o) {
  Config c = o.config.empty() ? Config() : Config::load(o.config);
  for (const auto& s : o.sets) c.set(s);
  return c;
}

void shorthand_set(RunOptions& o, std::size_t given, const std::string& flag, const std::string& assignment,
                   bool path) {
  // A path's two spellings of one file (./x.csv, x.csv) are one value.
  const auto same = [path](const Value& a, const Value& b) {
    if (a == b) return true;
    const auto* x = std::get_if<std::string>(&a);
    const auto* y = std::get_if<std::string>(&b);
    std::error_code ec, ec2;
    return path && x && y && !x->empty() && !y->empty() &&
           std::filesystem::weakly_canonical(*x, ec) == std::filesystem::weakly_canonical(*y, ec2) && !ec && !ec2;
  };
  Config mine, theirs;
  try {
    for (std::size_t i = 0; i < given; ++i) mine.set(o.sets[i]);
  } catch (const InputError&) {  // load_config reports it
  }
  theirs.set(assignment);
  bool given_already = !theirs.entries().empty();
  for (const auto& [key, e] : theirs.entries()) {
    const auto it = mine.entries().find(key);
    if (it != mine.entries().end() && !same(it->second.value, e.value))
      throw InputError(text_cut(flag) + " and " + it->second.origin + " give the key '" + key +
                       "' two values: give it once");
    given_already = given_already && it != mine.entries().end();
  }
  if (!given_already) o.sets.push_back(assignment);  // a --set gave it (maybe spelled otherwise): once
}

CLI::Validator path_arg(bool output) {
  return CLI::Validator(
      [output](std::string& s) -> std::string {
        if (s.empty()) return "the path is empty: expected a " + std::string(output ? "path to write to" : "file");
        if (s == "--") return "'--' is no path (the option's value is missing?): expected a path";
        if (s[0] == '-')
          return "'" + text_cut(s, 40) + "' begins with '-' (another option, or the value missing?): give a path " +
                 "that does not, e.g. './" + text_cut(s, 40) + "'";
        if (output) return "";  // output_path_check
        if (!valid_utf8(s)) return "the path '" + text_cut(s, 40) + "' is not valid UTF-8: expected a UTF-8 path";
        const std::string head = "'" + s.substr(0, 40) + (s.size() > 40 ? "...'" : "'");
        if (s.size() > kPathMax)
          return "the path " + head + " is " + std::to_string(s.size()) + " characters long: expected at most " +
                 std::to_string(kPathMax);
        for (const auto& part : std::filesystem::path(s))
          if (part.string().size() > kNameMax)
            return "the path " + head + " has a component of " + std::to_string(part.string().size()) +
                   " characters: a file name has at most " + std::to_string(kNameMax);
        return "";
      },
      output ? "PATH" : "FILE");
}

CLI::Validator regular_file_arg() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        const std::string kind = path_kind(s, /*follow=*/true);  // what a symbolic link points to
        if (kind == "a regular file") return "";
        return "'" + text_cut(s, 400) + "'" + (kind == "nothing" ? ": no such file" : " is " + kind) +
               ": expected a regular file";
      },
      "FILE");
}

CLI::Validator int_arg(long long lo, long long hi) {
  return CLI::Validator(
      [lo, hi](std::string& s) -> std::string {
        long long v = 0;
        const auto [end, err] = std::from_chars(s.data(), s.data() + s.size(), v);
        const std::string range = "expected an integer from " + std::to_string(lo) + " to " + std::to_string(hi);
        if (s.empty() || err != std::errc() || end != s.data() + s.size()) return "value '" + s + "': " + range;
        if (v < lo || v > hi) return "value " + s + " is out of range: " + range;
        s = std::to_string(v);  // as read here: CLI11 would take "010" as octal 8
        return "";
      },
      "INT in [" + std::to_string(lo) + " - " + std::to_string(hi) + "]");
}

CLI::Validator number_arg(double lo, double hi) {
  const std::string range = "expected a finite number from " + value_text(lo) + " to " + value_text(hi);
  return CLI::Validator(
      [lo, hi, range](std::string& s) -> std::string {
        double v = 0;
        const auto [end, err] = std::from_chars(s.data(), s.data() + s.size(), v);
        if (s.empty() || err != std::errc() || end != s.data() + s.size())
          return "value '" + text_cut(s) + "': " + range;
        if (!(v >= lo && v <= hi)) return "value " + text_cut(s) + " is out of range: " + range;
        return "";
      },
      "NUMBER in [" + value_text(lo) + " - " + value_text(hi) + "]");
}

CLI::Validator choice_arg(const std::vector<std::string>& names, const std::string& what) {
  const std::string list = join(names);
  return CLI::Validator(
      [names, what, list](std::string& s) -> std::string {
        if (std::find(names.begin(), names.end(), s) != names.end()) return "";
        return "'" + s + "' is not " + what + did_you_mean(s, names) + ": expected one of " + list;
      },
      "{" + list + "}");
}

std::uint64_t seed_parse(const std::string& text) {
  std::uint64_t v = 0;
  const bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
  const auto [end, err] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (!digits || err != std::errc() || end != text.data() + text.size())
    throw InputError("--seed '" + text + "': expected an integer from 0 to 18446744073709551615 (2^64 - 1)");
  return v;
}

}  // namespace sa
