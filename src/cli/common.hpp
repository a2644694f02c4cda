#pragma once
// Options shared by every sabench subcommand that runs something.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "episode/experiment.hpp"
#include "util/config.hpp"
#include "util/registry.hpp"

namespace sa {

struct RunOptions {
  std::string config;             // --config FILE.toml
  std::vector<std::string> sets;  // --set key=value, applied after the file, in order
  std::string out;                // --out DIR (or FILE for render)
  std::uint64_t seed = 1;         // --seed N
};

// --config, --set, --out (with its path check; required unless out_optional: a subcommand with
// --check asks for it itself) and, with_seed, --seed.
void add_run_options(CLI::App* cmd, RunOptions& o, const std::string& out_help, bool with_seed,
                     bool out_optional = false);

// --video FILE.mp4 and --quiet of the experiment subcommands.
void add_view_options(CLI::App* cmd, RunView& v);

// The help's layout (main sets it before any subcommand is added; they inherit it): an option's
// value named once (FILE, not CLI11's TEXT:FILE:FILE), a flag without CLI11's {false}, and
// REQUIRED where an option must be given.
std::shared_ptr<CLI::Formatter> help_formatter();

// The config file (if any) with the --set overrides applied.
Config load_config(const RunOptions& o);

// A flag that is a shorthand for config keys (--mode for mode, --log for operator.log and
// operator.source): its assignment is appended to o.sets, after the user's own --set (the first
// `given` of o.sets), so it wins over the config file. InputError naming both spellings when one of
// the user's --set gives a key of the assignment another value (the same value is accepted; with
// path, the same file by another spelling too: ./x.csv and x.csv).
void shorthand_set(RunOptions& o, std::size_t given, const std::string& flag, const std::string& assignment,
                   bool path = false);

// Validators with plain messages, for CLI11's ->check().
// A path: not empty, not beginning with '-' (an option's name, or "--": the value missing); a file to read: at most
// kPathMax characters, no name longer than kNameMax (util/output_dir.hpp). An output path's length is checked where
// every output path is, made absolute (output_path_check).
CLI::Validator path_arg(bool output);
// An existing regular file (not a directory, FIFO or device: reading those would block or fail).
CLI::Validator regular_file_arg();
// A whole number from lo to hi (use with transform: it passes the number on as read, in decimal), e.g. "value 0 is out
// of range: expected an integer from 1 to 1920".
CLI::Validator int_arg(long long lo, long long hi);
// A finite number from lo to hi, said as int_arg says it (CLI11's Range: "Value -1 not in range
// 0.000000 to 1.000000", and NaN let through).
CLI::Validator number_arg(double lo, double hi);

// One of names, e.g. "'modulaton' is not a mode (did you mean modulation?): expected one of ...".
CLI::Validator choice_arg(const std::vector<std::string>& names, const std::string& what);

// --seed's text: a decimal integer from 0 to 2^64 - 1, else InputError naming --seed and the range
// (CLI11 itself would clamp 2^64 to 2^64 - 1 and read "010" as octal).
std::uint64_t seed_parse(const std::string& text);

// A subcommand: its name and how it adds itself to the command line. Each registers itself in its
// own file (cli/cmd_NAME.cpp, util/registry.hpp); main adds every registered one.
struct SubcommandDef {
  static constexpr const char* kKind = "subcommand";
  const char* name;
  void (*add)(CLI::App& app);
};

}  // namespace sa
