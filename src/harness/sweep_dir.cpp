#include "harness/sweep_dir.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <map>

#include "harness/atomic_file.hpp"
#include "robot/scene.hpp"
#include "util/build_info.hpp"
#include "util/error.hpp"
#include "util/output_dir.hpp"

namespace sa {

namespace fs = std::filesystem;

namespace {

// The files a sweep writes at its top level.
constexpr const char* kLayoutFiles[] = {"sweep.json", "runs.csv", "runs_timing.csv", "summary.json",
                                        "summary_timing.json"};
bool is_layout_file(const std::string& n) {
  for (const char* f : kLayoutFiles)
    if (n == f) return true;
  return false;
}

}  // namespace

namespace {

bool digits(const std::string& s) { return !s.empty() && s.find_first_not_of("0123456789") == std::string::npos; }

// A JSON file sabench wrote (`what` names it in messages): nullopt if missing, InputError naming
// the file if it is not JSON (truncated, edited).
std::optional<nlohmann::json> read_json(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (fs::symlink_status(path, ec).type() == fs::file_type::not_found) return std::nullopt;
  try {
    return nlohmann::json::parse(read_text(path));
  } catch (const nlohmann::json::parse_error& e) {
    std::string why = e.what();
    if (const auto p = why.find("] "); p != std::string::npos) why = why.substr(p + 2);  // no "[json.exception...]"
    throw InputError("'" + path + "': not valid JSON (" + why + "): expected " + what + " as sabench writes it");
  }
}

enum class Field { String, Count, Number, Bool, Params };

// InputError naming the file and the field unless j (an object) has each field with its type.
void need(const nlohmann::json& j, const std::string& path,
          std::initializer_list<std::pair<const char*, Field>> fields) {
  if (!j.is_object()) throw InputError("'" + path + "': expected a JSON object, got " + j.type_name());
  for (const auto& [name, type] : fields) {
    if (!j.contains(name)) throw InputError("'" + path + "': field '" + name + "' is missing");
    const nlohmann::json& v = j[name];
    bool ok = false;
    const char* want = "";
    switch (type) {
      case Field::String: ok = v.is_string(), want = "a string"; break;
      case Field::Count:
        ok = v.is_number_integer() && v.get<std::int64_t>() >= 0, want = "a non-negative integer";
        break;
      case Field::Number: ok = v.is_number(), want = "a number"; break;
      case Field::Bool: ok = v.is_boolean(), want = "true or false"; break;
      case Field::Params:
        ok = v.is_array() && std::all_of(v.begin(), v.end(), [](const nlohmann::json& p) {
               return p.is_array() && p.size() == 3 && p[0].is_string() && p[1].is_string() && p[2].is_string();
             });
        want = "a list of [key, value, shown value] strings";
        break;
    }
    if (!ok)
      throw InputError("'" + path + "': field '" + name + "': expected " + want + ", got " + v.dump().substr(0, 60));
  }
}

// A run record runs/ID.json, checked field by field.
std::optional<nlohmann::json> record_read(const std::string& path) {
  auto rec = read_json(path, "a sweep's run record");
  if (!rec) return rec;
  need(*rec, path,
       {{"index", Field::Count},
        {"id", Field::String},
        {"key", Field::String},
        {"status", Field::String},
        {"params", Field::Params},
        {"seed", Field::Count},
        {"wall_s", Field::Number},
        {"error", Field::String},
        {"host", Field::String}});
  const std::string stem = fs::path(path).stem().string();
  const auto nz = stem.find_first_not_of('0');
  if ((*rec)["id"] != stem ||
      (nz == std::string::npos ? "0" : stem.substr(nz)) != std::to_string((*rec)["index"].get<std::int64_t>()))
    throw InputError("'" + path + "': fields 'id' " + (*rec)["id"].dump() + " and 'index' " + (*rec)["index"].dump() +
                     " are not those of the file's run " + stem);
  return rec;
}

// The record files of dir/runs (ID.json, ID all digits), sorted.
std::vector<std::string> record_files(const std::string& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(fs::path(dir) / "runs", ec)) {
    const fs::path& p = e.path();
    if (p.extension() == ".json" && digits(p.stem().string())) out.push_back(p.string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

bool dir_empty(const std::string& dir) {
  std::error_code ec;
  const bool empty = fs::is_empty(dir, ec);
  // A directory that cannot be read is not "not empty" (under ulimit -n a new --out was so refused).
  if (ec && ec != std::errc::no_such_file_or_directory)
    throw RuntimeError("--out '" + dir + "': cannot read: " + ec.message());
  return empty;
}

// The first entry of dir that a sweep does not write (empty if none): the layout above, OutputDir's
// and write_text_atomic's hidden siblings.
std::string foreign_entry(const std::string& dir) {
  std::error_code ec;
  const auto hidden_tmp = [](const std::string& n) {
    return n.size() > 1 && n[0] == '.' &&
           (n.find(".tmp-") != std::string::npos || n.find(".partial-") != std::string::npos ||
            n.find(".old-") != std::string::npos);
  };
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    std::string n = e.path().filename().string();
    const bool is_dir = e.is_directory(ec);
    if ((n == "runs" || n == "logs") && is_dir) continue;
    if (is_layout_file(n) && !is_dir) continue;
    if (!hidden_tmp(n)) return n;
  }
  for (const auto& e : fs::directory_iterator(fs::path(dir) / "runs", ec)) {
    const fs::path& p = e.path();
    const std::string n = p.filename().string();
    if (digits(n) || (p.extension() == ".json" && digits(p.stem().string())) || hidden_tmp(n)) continue;
    return "runs/" + n;
  }
  for (const auto& e : fs::directory_iterator(fs::path(dir) / "logs", ec)) {
    const fs::path& p = e.path();
    if (p.extension() == ".log" && digits(p.stem().string())) continue;
    return "logs/" + p.filename().string();
  }
  return "";
}

std::string identity(const std::string& version, const std::string& revision) {
  return "sabench " + version + (revision == "unknown" ? " (git revision unknown)" : " at git revision " + revision);
}

// A record of a run that is kept (not failed, its directory has metrics.json): its results count.
bool record_kept(const std::string& path, const nlohmann::json& rec) {
  const fs::path rd = fs::path(path).parent_path() / fs::path(path).stem();
  return rec.value("status", "") != "failed" && fs::is_regular_file(rd / "metrics.json");
}

// Every record of dir must be the run of this sweep at its index, and a kept one this sabench's,
// run with its scene as it compiles now. Returns each kept run's scene and its digest.
std::map<std::string, std::string> check_records(const std::string& dir, const SweepFile& s,
                                                 const std::vector<RunSpec>& runs) {
  std::map<std::string, std::string> now;  // scene -> its digest now (compiled once)
  const auto scene_kept = [&](const std::string& path) {
    const auto [scene, was] = run_scene((fs::path(path).parent_path() / fs::path(path).stem()).string());
    if (scene.empty()) return;
    auto it = now.find(scene);
    if (it == now.end()) {
      // A scene that does not load now is said as such (it was "another scene" when only
      // SABENCH_DATA_DIR pointed elsewhere): the runs could not run with it either.
      it = now.emplace(scene, scene_digest(scene_load(scene).get())).first;
    }
    if (it->second != was)
      throw InputError("--out '" + dir + "' holds runs of another scene: '" + path + "' ran scene '" + scene +
                       "', whose model had digest " + was + "; it now compiles to " + it->second +
                       ". The runs of one sweep use one scene: restore the scene file, or pass --fresh to run them "
                       "all again with it as it is, or another --out");
  };
  for (const auto& path : record_files(dir)) {
    const auto rec = record_read(path);
    const auto index = (*rec)["index"].get<std::int64_t>();
    if (index < static_cast<std::int64_t>(runs.size()) && (*rec)["key"] == runs[static_cast<std::size_t>(index)].key) {
      if (const std::string by = run_recorded_by(*rec); record_kept(path, *rec) && by != sabench_identity())
        throw InputError("--out '" + dir + "' holds runs of another sabench: '" + path + "' was recorded by " + by +
                         ", this is " + sabench_identity() +
                         ". The runs of one sweep come from one sabench (its results are those of the build that "
                         "ran it): pass --fresh to run them all again with this one, or another --out, or resume "
                         "with the sabench that recorded them");
      if (record_kept(path, *rec)) scene_kept(path);
      continue;
    }
    throw InputError(
        "--out '" + dir + "' holds runs of a different sweep: '" + path + "' has key " +
        (*rec)["key"].get<std::string>() + ", not that of run " + (*rec)["id"].get<std::string>() + " of " + s.path +
        (s.quick ? " --quick" : "") +
        (index < static_cast<std::int64_t>(runs.size()) ? " (" + runs[static_cast<std::size_t>(index)].key + ")"
                                                        : " (which has " + std::to_string(runs.size()) + " runs)") +
        ". Results of two sweep definitions are never mixed: pass another --out, or --fresh to discard the "
        "old results");
  }
  return now;
}

// what: how dir is named in messages ("--out 'DIR'"); shared: a reader's lock (merge's inputs),
// which a writer's refuses and which refuses a writer.
DirLock lock_dir(const std::string& dir, const std::string& what, bool shared) {
  const int fd = open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw RuntimeError(what + ": cannot open: " + std::strerror(errno));
  if (flock(fd, (shared ? LOCK_SH : LOCK_EX) | LOCK_NB) != 0) {
    const int err = errno;
    close(fd);
    if (err == EWOULDBLOCK)
      throw InputError(what +
                       (shared ? " is in use: a sabench sweep or merge is writing into it"
                               : " is in use: another sabench sweep or merge is writing into it, or a merge "
                                 "reading it") +
                       " (it holds the directory's lock); wait for it to end" +
                       (shared ? std::string() : ", or give another --out"));
    throw RuntimeError(what + ": cannot lock: " + std::strerror(err));
  }
  return DirLock(fd);
}

DirLock lock_dir(const std::string& dir) { return lock_dir(dir, "--out '" + dir + "'", /*shared=*/false); }

void make_layout(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(fs::path(dir) / "runs", ec);
  if (!ec) fs::create_directories(fs::path(dir) / "logs", ec);
  if (ec) throw RuntimeError("--out '" + dir + "': cannot create directory: " + ec.message());
}

// Creates dir and its missing parents; if that fails, none of them is left.
void make_dir(const std::string& dir) {
  const std::vector<std::string> made = output_parents_make(dir);
  std::error_code ec;
  fs::create_directory(dir, ec);
  if (ec) {
    output_parents_remove(made);
    throw RuntimeError("--out '" + dir + "': cannot create directory: " + ec.message());
  }
}

}  // namespace

DirLock& DirLock::operator=(DirLock&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) close(fd_);
    fd_ = o.fd_;
    o.fd_ = -1;
  }
  return *this;
}

DirLock::~DirLock() {
  if (fd_ >= 0) close(fd_);  // releases the flock
}

std::optional<nlohmann::json> sweep_dir_info(const std::string& dir) {
  const std::string path = dir + "/sweep.json";
  auto j = read_json(path, "a sweep's sweep.json");
  if (j)
    need(*j, path,
         {{"sweep", Field::String},
          {"file", Field::String},
          {"experiment", Field::String},
          {"hash", Field::String},
          {"runs", Field::Count},
          {"quick", Field::Bool}});
  return j;
}

std::map<std::string, std::string> sweep_dir_check(const std::string& dir, const SweepFile& s,
                                                   const std::vector<RunSpec>& runs, bool fresh) {
  if (!output_dir_exists(dir, /*follow_link=*/true) || dir_empty(dir)) return {};
  if (auto info = sweep_dir_info(dir)) {
    if (fresh) return {};
    if ((*info)["hash"] != s.hash) {
      // The same sweep file's text: what changed is the config file it names (or the --quick form).
      const bool same_text = info->value("text", "") == read_text(s.path) && info->value("quick", false) == s.quick;
      throw InputError("--out '" + dir + "' holds the results of a different sweep (" +
                       (*info)["sweep"].get<std::string>() + ", hash " + (*info)["hash"].get<std::string>() + "); " +
                       s.path + (s.quick ? " --quick" : "") + " now has hash " + s.hash +
                       (same_text && !s.config.empty()
                            ? " (its text is the same: the config file it names, '" + s.config + "', changed)"
                            : "") +
                       ". Results of two sweep definitions are never mixed: pass another --out, or --fresh to discard "
                       "the old results");
    }
    return check_records(dir, s, runs);
  }
  // No sweep.json: a sweep directory only if it holds nothing but a sweep's files, and (to be
  // continued) run records of this sweep.
  const std::string f = foreign_entry(dir);
  if (!f.empty())
    throw InputError("--out '" + dir +
                     "' is not empty and is not a sabench sweep directory (no sweep.json; it holds '" + f +
                     "'): sabench writes a sweep into a new or empty directory, or continues its own");
  if (fresh) return {};
  if (record_files(dir).empty())
    throw InputError("--out '" + dir +
                     "' has no sweep.json and no run records: nothing shows which sweep it belongs "
                     "to; give a new or empty directory, or --fresh to discard what is there");
  return check_records(dir, s, runs);
}

DirLock sweep_dir_lock_input(const std::string& dir, const std::string& reader) {
  return lock_dir(dir, reader + ": '" + dir + "'", /*shared=*/true);
}

DirLock sweep_dir_lock(const std::string& dir) {
  if (!output_dir_exists(dir, /*follow_link=*/true)) return {};
  return lock_dir(dir);
}

std::map<std::string, std::string> sweep_dir_open(const std::string& dir, const SweepFile& s,
                                                  const std::vector<RunSpec>& runs, bool fresh, DirLock& lock) {
  sweep_dir_check(dir, s, runs, fresh);
  make_dir(dir);
  if (!lock.held()) lock = lock_dir(dir);
  auto scenes = sweep_dir_check(dir, s, runs, fresh);  // again: another process may have written before the lock
  std::error_code ec;
  if (fresh) {
    for (const char* f : kLayoutFiles) fs::remove(fs::path(dir) / f, ec);
    for (const char* d : {"runs", "logs"}) fs::remove_all(fs::path(dir) / d, ec);
  }
  make_layout(dir);  // also after logs/ or runs/ were deleted by hand
  if (!sweep_dir_info(dir)) {
    const nlohmann::json j = {{"sweep", s.name},
                              {"file", s.path},
                              {"quick", s.quick},
                              {"experiment", s.experiment},
                              {"hash", s.hash},
                              {"runs", runs.size()},
                              {"description", s.description},
                              {"text", read_text(s.path)}};
    write_text_atomic(dir + "/sweep.json", j.dump(2) + "\n");
  }
  // A sweep killed with SIGKILL cannot discard its children's work: they die (PR_SET_PDEATHSIG)
  // leaving OutputDir's hidden ".ID.partial-PID" / ".ID.old-PID" siblings: removed so a rerun
  // starts clean.
  output_dir_remove_stale(dir + "/runs");
  return scenes;
}

DirLock sweep_dir_open_merge(const std::string& dir, const nlohmann::json& info) {
  const auto check = [&] {
    if (!output_dir_exists(dir, /*follow_link=*/true) || dir_empty(dir)) return;
    const auto existing = sweep_dir_info(dir);
    if (!existing)
      throw InputError("merge: --out '" + dir +
                       "' is not empty and is not a sweep directory (no sweep.json): merge "
                       "into a new or empty directory");
    if ((*existing)["hash"] != info["hash"])
      throw InputError("merge: --out '" + dir + "' holds the results of a different sweep (hash " +
                       (*existing)["hash"].get<std::string>() + "); choose another --out");
  };
  DirLock lock = sweep_dir_lock(dir);
  check();
  make_dir(dir);
  if (!lock.held()) lock = lock_dir(dir);
  check();
  make_layout(dir);
  write_text_atomic(dir + "/sweep.json", info.dump(2) + "\n");
  return lock;
}

std::string run_dir(const std::string& dir, const RunSpec& r) { return dir + "/runs/" + r.id; }
std::string run_log(const std::string& dir, const RunSpec& r) { return dir + "/logs/" + r.id + ".log"; }

std::optional<nlohmann::json> run_finished(const std::string& dir, const RunSpec& r) {
  auto rec = record_read(run_dir(dir, r) + ".json");
  if (!rec || (*rec)["key"] != r.key || (*rec)["status"] == "failed") return std::nullopt;
  if (!fs::is_regular_file(run_dir(dir, r) + "/metrics.json")) return std::nullopt;
  return rec;
}

void run_record_write(const std::string& dir, const RunSpec& r, const nlohmann::json& record) {
  write_text_atomic(run_dir(dir, r) + ".json", record.dump(2) + "\n");
}

void run_discard(const std::string& dir, const RunSpec& r, int child_pid) {
  std::error_code ec;
  const std::string pid = std::to_string(child_pid);
  fs::remove_all(dir + "/runs/." + r.id + ".partial-" + pid, ec);
  // Killed between OutputDir's two renames: the old directory sits aside; the run is redone anyway.
  fs::remove_all(dir + "/runs/." + r.id + ".old-" + pid, ec);
  fs::remove(run_dir(dir, r) + ".json", ec);
}

std::string run_recorded_by(const nlohmann::json& record) {
  const nlohmann::json ctx = record.value("context", nlohmann::json::object());
  if (!ctx.is_object() || !ctx.contains("sabench") || !ctx["sabench"].is_string())
    return "an sabench that recorded no version";
  const nlohmann::json rev = ctx.value("git_revision", nlohmann::json("unknown"));
  return identity(ctx["sabench"].get<std::string>(), rev.is_string() ? rev.get<std::string>() : "unknown");
}

std::string sabench_identity() { return identity(build_info().version, build_info().git_revision); }

std::pair<std::string, std::string> run_scene(const std::string& run_dir) {
  const auto m = nlohmann::json::parse(read_text(run_dir + "/metrics.json"), nullptr, false);
  if (!m.is_object() || !m.contains("inputs") || !m["inputs"].is_object()) return {};
  const nlohmann::json& in = m["inputs"];
  if (!in.contains("scene") || !in["scene"].is_string() || !in.contains("scene_digest") ||
      !in["scene_digest"].is_string())
    return {};
  return {in["scene"].get<std::string>(), in["scene_digest"].get<std::string>()};
}

std::vector<nlohmann::json> run_records(const std::string& dir) {
  std::vector<nlohmann::json> out;
  for (const auto& path : record_files(dir)) {
    auto rec = record_read(path);
    const fs::path rd = fs::path(path).parent_path() / fs::path(path).stem();
    if ((*rec)["status"] != "failed" && !fs::is_regular_file(rd / "metrics.json")) continue;
    out.push_back(std::move(*rec));
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    return a["index"].template get<int>() < b["index"].template get<int>();
  });
  return out;
}

}  // namespace sa
