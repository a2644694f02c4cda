#include "harness/merge.hpp"

#include <unistd.h>

#include <filesystem>
#include <map>

#include "harness/atomic_file.hpp"
#include "harness/sweep_dir.hpp"
#include "harness/sweep_results.hpp"
#include "harness/sweep_run.hpp"
#include "util/error.hpp"
#include "util/output_dir.hpp"
#include "util/progress.hpp"

namespace sa {

namespace fs = std::filesystem;

namespace {

void copy_dir_atomic(const fs::path& from, const fs::path& to) {
  // Named as OutputDir names its partial sibling: a sweep into out removes it if this merge died.
  const fs::path tmp =
      to.parent_path() / (std::string(".") + to.filename().string() + ".partial-" + std::to_string(getpid()));
  std::error_code ec;
  fs::remove_all(tmp, ec);
  try {
    tree_copy(from.string(), tmp.string());
  } catch (const RuntimeError&) {
    fs::remove_all(tmp, ec);  // the error form: a failed clean-up must not hide why the copy failed
    throw;
  }
  fs::remove_all(to, ec);
  fs::rename(tmp, to, ec);
  if (ec) {
    const std::string why = ec.message();
    fs::remove_all(tmp, ec);
    throw RuntimeError("cannot copy '" + from.string() + "' to '" + to.string() + "': " + why);
  }
}

// Copies the chosen runs (index -> input directory, record) into the opened directory out.
MergeOutcome merge_into(const std::string& out, const nlohmann::json& first,
                        const std::map<int, std::pair<std::string, nlohmann::json>>& chosen, bool quiet);

}  // namespace

MergeOutcome sweep_merge(const std::vector<std::string>& inputs, const std::string& out, bool quiet) {
  if (inputs.empty()) throw InputError("merge: give one or more sweep output directories");
  std::error_code ec;
  const fs::path out_abs = fs::weakly_canonical(out, ec);
  nlohmann::json first;
  std::map<fs::path, std::string> seen;  // each input's real path -> as given
  std::vector<DirLock> reading;          // each input's shared lock, until the merge ends
  for (const auto& d : inputs) {
    if (const std::string kind = path_kind(d, /*follow=*/true); kind != "a directory")
      throw InputError("merge: '" + d + "' is " + (kind == "nothing" ? "missing" : kind) +
                       ": expected a sweep output directory");
    const auto info = sweep_dir_info(d);
    if (!info) throw InputError("merge: '" + d + "' is not a sweep output directory (no sweep.json)");
    if (fs::weakly_canonical(d, ec) == out_abs)
      throw InputError("merge: --out '" + out + "' is also an input; merge into a new directory");
    if (const auto [it, added] = seen.emplace(fs::canonical(d, ec), d); !added)
      throw InputError("merge: '" + d + "' and '" + it->second + "' are the same directory: give each shard once");
    reading.push_back(sweep_dir_lock_input(d));
    if (first.is_null()) first = *info;
    else if (info->value("hash", "") != first.value("hash", ""))
      throw InputError("merge: '" + d + "' comes from a different sweep (" + info->value("sweep", "?") + ", hash " +
                       info->value("hash", "?") + ") than '" + inputs.front() + "' (" + first.value("sweep", "?") +
                       ", hash " + first.value("hash", "?") + "); only shards of one sweep can be merged");
    // The --quick form whose overrides change no run has the sweep's hash: the same runs, but the
    // merged directory would record one form, and its resume would name that one.
    if (const bool q = info->value("quick", false); q != first.value("quick", false))
      throw InputError("merge: '" + (q ? d : inputs.front()) + "' is the sweep's --quick form and '" +
                       (q ? inputs.front() : d) +
                       "' is not (its [quick] overrides change no run, so both have the hash " +
                       first.value("hash", "?") + "): merge shards of one form");
    // What the hash defines is the same in every shard: a field that differs was edited, and the
    // merge would take whichever input came first.
    for (const char* k : {"experiment", "runs"})
      if (info->value(k, nlohmann::json()) != first.value(k, nlohmann::json()))
        throw InputError("merge: '" + d + "/sweep.json' and '" + inputs.front() +
                         "/sweep.json' have the same hash but "
                         "differ in '" +
                         k + "' (" + text_cut(info->value(k, nlohmann::json()).dump(), 40) + ", " +
                         text_cut(first.value(k, nlohmann::json()).dump(), 40) +
                         "): one of them was changed after the sweep wrote it");
  }
  // Every record is read (and checked) before anything is written.
  std::vector<std::vector<nlohmann::json>> records;
  records.reserve(inputs.size());
  for (const auto& d : inputs) records.push_back(run_records(d));

  // Finished runs win over failed records of the same run; the first input wins among equals.
  std::map<int, std::pair<std::string, nlohmann::json>> chosen;  // index -> (input dir, record)
  for (size_t k = 0; k < inputs.size(); ++k)
    for (auto& rec : records[k]) {
      const std::string& d = inputs[k];
      const int i = rec["index"].get<int>();
      auto it = chosen.find(i);
      if (it != chosen.end() && it->second.second["key"] != rec["key"])
        throw InputError("merge: run " + rec["id"].get<std::string>() + " differs between '" + it->second.first +
                         "' and '" + d + "' (keys " + it->second.second["key"].get<std::string>() + ", " +
                         rec["key"].get<std::string>() + ")");
      const bool better = it == chosen.end() ||
                          (it->second.second.value("status", "") == "failed" && rec.value("status", "") != "failed");
      if (better) chosen[i] = {d, rec};
    }
  // One sabench for every run kept, the inputs' and those already in --out (merged before).
  std::pair<std::string, std::string> by;  // the first kept record's file, its sabench
  const auto same_sabench = [&](const std::string& dir, const nlohmann::json& rec) {
    if (rec.value("status", "") == "failed") return;
    const std::string file = dir + "/runs/" + rec["id"].get<std::string>() + ".json", who = run_recorded_by(rec);
    if (by.first.empty()) by = {file, who};
    else if (who != by.second)
      throw InputError(
          "merge: '" + file + "' was recorded by " + who + ", '" + by.first + "' by " + by.second +
          ": the runs of one sweep come from one sabench (its results are those of the build that ran "
          "it); merge the runs of one sabench, into a new --out (sabench sweep FILE --shard I/N --fresh runs a "
          "shard again)");
  };
  // And one model a scene name (a scene file edited between two shards' runs gives two).
  std::map<std::string, std::pair<std::string, std::string>> scenes;  // scene -> digest, the run that had it
  const auto same_scene = [&](const std::string& dir, const nlohmann::json& rec) {
    if (rec.value("status", "") == "failed") return;
    const std::string run = dir + "/runs/" + rec["id"].get<std::string>();
    const auto [scene, digest] = run_scene(run);
    if (scene.empty()) return;
    const auto [it, added] = scenes.emplace(scene, std::pair(digest, run));
    if (!added && it->second.first != digest)
      throw InputError("merge: '" + run + "' ran scene '" + scene + "' with digest " + digest + ", '" +
                       it->second.second + "' with digest " + it->second.first +
                       ": the scene file changed between them; the runs of one sweep use one scene");
  };
  if (const auto existing = output_dir_exists(out, /*follow_link=*/true) ? sweep_dir_info(out) : std::nullopt;
      existing && existing->value("hash", "") == first.value("hash", ""))
    for (const auto& rec : run_records(out)) same_sabench(out, rec), same_scene(out, rec);
  for (const auto& [i, src] : chosen) same_sabench(src.first, src.second), same_scene(src.first, src.second);
  const bool created = fs::symlink_status(out, ec).type() == fs::file_type::not_found;
  // A new --out made but not opened (a system failure: too many open files) goes too; a refusal
  // (InputError: another sweep holds it) leaves what another made alone.
  const DirLock lock = [&] {
    try {
      return sweep_dir_open_merge(out, first);
    } catch (const RuntimeError&) {
      if (created && !fs::remove(out, ec)) fs::remove_all(out, ec);  // rmdir takes no descriptor
      throw;
    }
  }();
  const SignalScope signals;  // a signal stops the merge between two runs
  try {
    MergeOutcome m = merge_into(out, first, chosen, quiet);
    if (m.signal && created) fs::remove_all(out, ec);  // nothing half-merged is left of a new directory
    return m;
  } catch (...) {
    if (created) fs::remove_all(out, ec);  // a merge that failed part-way leaves no new directory behind
    throw;
  }
}

namespace {

MergeOutcome merge_into(const std::string& out, const nlohmann::json& first,
                        const std::map<int, std::pair<std::string, nlohmann::json>>& chosen, bool quiet) {
  std::error_code ec;
  MergeOutcome m;
  m.total = first.value("runs", 0);
  m.sweep_file = first.value("file", "");
  m.quick = first.value("quick", false);
  Progress bar(static_cast<double>(chosen.size()), "merge " + first.value("sweep", std::string()), "runs", quiet);
  double done = 0;
  for (const auto& [i, src] : chosen) {
    if ((m.signal = sweep_signal_received())) break;
    bar.update(done++);
    const auto& [d, rec] = src;
    const std::string id = rec["id"].get<std::string>();
    if (rec.value("status", "") != "failed") {
      copy_dir_atomic(fs::path(d) / "runs" / id, fs::path(out) / "runs" / id);
      ++m.merged;
    }
    if (const std::string log = d + "/logs/" + id + ".log"; fs::exists(log, ec))
      tree_copy(log, out + "/logs/" + id + ".log");  // a log that cannot be copied fails the merge
    write_text_atomic(out + "/runs/" + id + ".json", rec.dump(2) + "\n");
  }
  bar.update(done);
  bar.finish();
  if (!m.signal) m.signal = sweep_signal_received();  // during the last run's copy
  if (m.signal) {
    sweep_results_write(out);  // an existing directory stays a whole sweep directory (a new one goes)
    return m;
  }
  const size_t width = std::max<size_t>(4, std::to_string(m.total ? m.total - 1 : 0).size());
  for (int i = 0; i < m.total; ++i) {
    auto it = chosen.find(i);
    if (it == chosen.end() || it->second.second.value("status", "") == "failed") {
      std::string id = std::to_string(i);
      id.insert(0, width - id.size(), '0');
      m.missing.push_back(id);
    }
  }
  sweep_results_write(out);
  return m;
}

}  // namespace

}  // namespace sa
