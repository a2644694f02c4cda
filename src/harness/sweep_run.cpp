#include "harness/sweep_run.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "harness/atomic_file.hpp"
#include "harness/machine_context.hpp"
#include "util/progress.hpp"
#include "harness/run_process.hpp"
#include "harness/sweep_dir.hpp"
#include "harness/sweep_plan.hpp"
#include "harness/sweep_results.hpp"
#include "util/error.hpp"
#include "util/output_dir.hpp"

namespace sa {

namespace fs = std::filesystem;

namespace {

volatile sig_atomic_t g_signal = 0;

void on_signal(int sig) {
  if (!g_signal) g_signal = sig;
}

// The line that says why a run failed: sabench's own error line if there is one, else the last.
std::string failure_line(const std::string& log) {
  std::string last, err;
  size_t pos = 0;
  while (pos < log.size()) {
    size_t nl = log.find('\n', pos);
    if (nl == std::string::npos) nl = log.size();
    const std::string line = log.substr(pos, nl - pos);
    if (!line.empty()) last = line;
    if (line.rfind("sabench: error:", 0) == 0) err = line;
    pos = nl + 1;
  }
  return err.empty() ? last : err;
}

// The child's error line without sabench's prefix.
std::string child_error(const std::string& output) {
  std::string why = failure_line(output);
  if (why.rfind("sabench: error: ", 0) == 0) why = why.substr(16);
  return why;
}

// Where the worker count came from, for a message.
std::string jobs_given(const SweepFile& s, const SweepOptions& o) {
  if (o.jobs > 0) return "--jobs " + std::to_string(o.jobs);
  if (s.jobs > 0) return s.path + ": jobs = " + std::to_string(s.jobs);
  return "the default (the CPUs)";
}

// A run is one thread: workers beyond the CPUs wait for them, each child holding its memory (a
// grasp run about 300 MB), and their timings measure the wait. More than kJobsPerCpu a CPU is
// refused (--jobs 4096 started 4096 children); more than one a CPU is warned of (jobs_warn).
constexpr int kJobsPerCpu = 4;

// --jobs, else the sweep file's jobs, else the CPUs this process may use; at most --max-jobs,
// at most n (no worker without a run), at least 1. InputError beyond kJobsPerCpu a CPU.
int worker_count(const SweepFile& s, const SweepOptions& o, size_t n) {
  int jobs = o.jobs > 0 ? o.jobs : s.jobs > 0 ? s.jobs : cpus_usable();
  if (o.max_jobs > 0) jobs = std::min(jobs, o.max_jobs);
  jobs = std::max(1, std::min<int>(jobs, static_cast<int>(n)));
  if (const int cpus = cpus_usable(); jobs > kJobsPerCpu * cpus)
    throw InputError(jobs_given(s, o) + ": " + std::to_string(jobs) + " runs at a time on " + std::to_string(cpus) +
                     " CPU(s) this process may use: expected at most " + std::to_string(kJobsPerCpu) + " per CPU, " +
                     std::to_string(kJobsPerCpu * cpus) + " here (each run is one thread; --max-jobs caps the count)");
  return jobs;
}

void jobs_warn(const SweepFile& s, const SweepOptions& o, size_t n) {
  if (const int jobs = worker_count(s, o, n), cpus = cpus_usable(); jobs > cpus)
    std::fprintf(stderr,
                 "sabench sweep: warning: %s: %d runs at a time on %d CPU(s): they wait for the CPUs, and their "
                 "timings (runs_timing.csv) include the wait\n",
                 jobs_given(s, o).c_str(), jobs, cpus);
}

std::string host_name() {
  char host[256] = "";
  gethostname(host, sizeof(host) - 1);
  return host;
}

}  // namespace

int sweep_signal_received() { return g_signal; }

SignalScope::SignalScope() {
  g_signal = 0;
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  for (int k = 0; k < kNumStopSignals; ++k) {
    sigaction(kStopSignals[k], nullptr, &old_[k]);
    set_[k] = (old_[k].sa_flags & SA_SIGINFO) != 0 || old_[k].sa_handler != SIG_IGN;
    if (set_[k]) sigaction(kStopSignals[k], &sa, nullptr);
  }
}

SignalScope::~SignalScope() {
  for (int k = 0; k < kNumStopSignals; ++k)
    if (set_[k]) sigaction(kStopSignals[k], &old_[k], nullptr);
}

std::string sweep_resume_command(const SweepFile& s, const SweepOptions& o) {
  std::vector<std::string> argv{"sabench", "sweep", s.path};
  if (s.quick) argv.push_back("--quick");
  if (!o.shard.all()) argv.insert(argv.end(), {"--shard", o.shard.str()});
  argv.insert(argv.end(), {"--out", o.out});
  if (o.jobs > 0) argv.insert(argv.end(), {"--jobs", std::to_string(o.jobs)});
  if (o.max_jobs > 0) argv.insert(argv.end(), {"--max-jobs", std::to_string(o.max_jobs)});
  return shell_line(argv);
}

void sweep_check(const SweepFile& s, const SweepOptions& o) {
  // One check per configuration: the shard's runs that differ only in seed share one.
  std::vector<RunSpec> distinct;
  std::set<std::string> seen;
  for (auto& r : sweep_runs(s)) {
    if (!o.shard.has(r.index)) continue;
    std::string config;
    for (const auto& a : r.params) (config += a.set()) += '\n';
    if (seen.insert(config).second) distinct.push_back(std::move(r));
  }
  const std::string binary = self_exe();
  const int jobs = worker_count(s, o, distinct.size());
  std::vector<ChildOutput> result(distinct.size());
  std::vector<char> ran(distinct.size(), 0);
  std::vector<std::string> errors(static_cast<std::size_t>(jobs));  // a check that could not be started
  std::atomic<size_t> next{0};
  std::atomic<bool> refused{false};
  // 10^4 configurations take minutes to check: the pass shows its progress as the runs do.
  Progress bar(static_cast<double>(distinct.size()), s.name + " (checking each configuration first)", "configurations",
               o.quiet);
  std::mutex bar_mutex;
  std::size_t checked = 0;
  auto worker = [&](int k) {
    try {
      // Checks are taken in index order and none starts after a refusal, so every check before
      // the first refused one has run: the one reported is the lowest refused index.
      for (size_t i; !refused && (i = next++) < distinct.size();) {
        result[i] = child_run(check_command(s, distinct[i], binary));
        ran[i] = 1;
        if (result[i].exit.code != 0) refused = true;
        const std::lock_guard<std::mutex> lock(bar_mutex);
        bar.update(static_cast<double>(++checked));
      }
    } catch (const std::exception& e) {
      errors[static_cast<std::size_t>(k)] = e.what();
      refused = true;
    }
  };
  std::vector<std::thread> threads;
  threads.reserve(static_cast<std::size_t>(jobs));
  for (int k = 0; k < jobs; ++k) threads.emplace_back(worker, k);
  for (auto& t : threads) t.join();
  bar.finish();
  for (size_t i = 0; i < distinct.size(); ++i) {
    if (!ran[i] || result[i].exit.code == 0) continue;
    const RunSpec& r = distinct[i];
    std::string params;
    for (const auto& a : r.params) params += (params.empty() ? "" : ", ") + a.key + "=" + value_shortest(a.value);
    const std::string what = "run " + r.id + (params.empty() ? "" : " (" + params + ")");
    const ChildExit& e = result[i].exit;
    if (e.code == kExitUsage)
      throw InputError(what +
                       " refused its configuration, nothing was run or written: " + child_error(result[i].output));
    throw RuntimeError(what + ": its configuration check " +
                       (e.signal ? "was killed by signal " + std::to_string(e.signal) + " (" + strsignal(e.signal) + ")"
                                 : "failed (exit status " + std::to_string(e.code) + ")") +
                       ": " + child_error(result[i].output) + "; nothing was run or written");
  }
  for (const auto& e : errors)
    if (!e.empty()) throw RuntimeError("the configuration checks could not run: " + e);
}

namespace {

// What the workers share: the runs to do, the counts, the children alive (which a signal stops).
struct SweepPool {
  SweepPool(const SweepFile& sweep, const SweepOptions& opts, std::vector<const RunSpec*> runs)
      : s(sweep), o(opts), pending(std::move(runs)), binary(self_exe()), host(host_name()) {}
  const SweepFile& s;
  const SweepOptions& o;
  const std::vector<const RunSpec*> pending;
  const std::string binary, host;
  std::atomic<size_t> next{0};
  std::atomic<int> done{0}, failed{0}, stopped{0}, discarded{0}, workers_left{0};
  std::atomic<bool> halt{false};  // a run rejected its configuration: start no more
  std::mutex mu;                  // guards active, the errors, scenes and stderr
  std::set<pid_t> active;
  std::string usage_error, worker_error;      // the first run that refused its config; an exception in a worker
  std::string changed_error;                  // the config file or a scene changed while the sweep ran
  std::map<std::string, std::string> scenes;  // scene -> the digest of the model its runs compiled
};

// Whether the sweep's config file still has the keys and values the sweep's hash covers: the
// children read the file, so an edit while the sweep runs would give runs of another sweep under
// this one's hash. Sets w.changed_error (and halts) when it does not.
bool config_kept(SweepPool& w, const RunSpec& r) {
  if (w.s.config.empty()) return true;
  std::string now;
  try {
    now = sweep_config_digest(w.s.config);
  } catch (const std::exception& e) {
    now = std::string("unreadable: ") + e.what();
  }
  if (now == w.s.config_digest) return true;
  std::lock_guard<std::mutex> lock(w.mu);
  w.halt = true;
  if (w.changed_error.empty())
    w.changed_error = "the config file '" + w.s.config +
                      "' changed while the sweep ran (its keys and values had digest " + w.s.config_digest + ", now " +
                      now + "): run " + r.id + " was not recorded";
  return false;
}

// Whether finished run r compiled its scene to the model the sweep's other runs with that scene
// did (the first one's, or the resumed runs'): a scene file edited while the sweep runs would mix
// runs of two scenes under one hash. Sets w.changed_error (and halts) when it does not.
bool scene_kept(SweepPool& w, const RunSpec& r) {
  if (!fs::is_regular_file(run_dir(w.o.out, r) + "/metrics.json")) return true;
  const auto [scene, digest] = run_scene(run_dir(w.o.out, r));
  if (scene.empty()) return true;
  std::lock_guard<std::mutex> lock(w.mu);
  const auto [it, first] = w.scenes.emplace(scene, digest);
  if (first || it->second == digest) return true;
  w.halt = true;
  if (w.changed_error.empty())
    w.changed_error = "the scene '" + scene +
                      "' changed while the sweep ran (its runs compiled it to a model with digest " + it->second +
                      ", run " + r.id + " to one with digest " + digest + "): run " + r.id + " was not recorded";
  return false;
}

// The runs of this shard not finished in the directory yet.
std::vector<const RunSpec*> pending_runs(const std::vector<RunSpec>& runs, const SweepOptions& o, SweepOutcome& out) {
  std::vector<const RunSpec*> pending;
  for (const auto& r : runs) {
    if (!o.shard.has(r.index)) continue;
    ++out.in_shard;
    if (run_finished(o.out, r)) ++out.skipped;
    else pending.push_back(&r);
  }
  return pending;
}

// The sweep's record of a run that ended with e (its status: ok, stopped or failed).
nlohmann::json run_record(const SweepPool& w, const RunSpec& r, const std::vector<std::string>& argv,
                          const ChildExit& e, bool has_metrics) {
  nlohmann::json params = nlohmann::json::array();
  for (const auto& a : r.params) params.push_back({a.key, a.value, value_display(a.value)});
  nlohmann::json rec = {{"index", r.index},
                        {"id", r.id},
                        {"key", r.key},
                        {"params", params},
                        {"seed", r.seed},
                        {"exit_code", e.code},
                        {"signal", e.signal},
                        {"wall_s", e.wall_s},
                        {"host", w.host},
                        {"command", shell_line(argv)},
                        // Where and when this run's timings were measured: kept with the run, so a
                        // resumed or merged sweep never claims another machine for them.
                        {"context", machine_context()}};
  std::string status = "ok", error;
  if (e.code != 0) {
    error = e.signal ? "killed by signal " + std::to_string(e.signal) + " (" + strsignal(e.signal) + ")"
                     : "exit status " + std::to_string(e.code) + ": " + failure_line(read_text(run_log(w.o.out, r)));
    // Exit 1 with a committed directory: the experiment ran and recorded why it stopped.
    status = e.code == kExitRuntime && has_metrics ? "stopped" : "failed";
  }
  rec["status"] = status;
  rec["error"] = error;
  return rec;
}

// One run: its child started and waited for, then discarded (stopped by a signal), reported (it
// refused its configuration) or recorded. False when no child was started (a signal came first).
bool run_one(SweepPool& w, const RunSpec& r) {
  std::error_code ec;
  // Not finished, so a record here is left over from an attempt that was cut off. The run's
  // directory stays: the child's OutputDir replaces it (a sabench result) or refuses it.
  fs::remove(run_dir(w.o.out, r) + ".json", ec);
  auto argv = run_command(w.s, r, w.binary, run_dir(w.o.out, r));
  argv.insert(argv.end() - 2, "--quiet");  // before --out: a run's progress would only fill its log
  if (w.o.video && r.seed == w.s.seeds.front()) argv.insert(argv.end() - 2, {"--video", "video.mp4"});
  if (!config_kept(w, r)) return false;
  const double started = now_s();
  pid_t pid;
  {
    std::lock_guard<std::mutex> lock(w.mu);
    if (g_signal) return false;  // checked under the lock: the main thread stops every pid in `active`
    pid = child_start(argv, run_log(w.o.out, r), run_dir(w.o.out, r));
    w.active.insert(pid);
  }
  const ChildExit e = child_wait(pid, started);
  {
    std::lock_guard<std::mutex> lock(w.mu);
    w.active.erase(pid);
  }
  // A child killed (SIGKILL, a crash) left its hidden partial directory: gone now, not at the next
  // resume (its old results put back if it died between its two renames).
  if (e.signal) output_dir_remove_stale(w.o.out + "/runs", r.id);
  if (e.code != 0 && g_signal) {  // stopped by us: the run never happened
    run_discard(w.o.out, r, pid);
    ++w.discarded;
    return true;
  }
  if (!config_kept(w, r) || !scene_kept(w, r)) {  // it may have read the other file: its result goes
    run_discard(w.o.out, r, pid);
    fs::remove_all(run_dir(w.o.out, r), ec);
    ++w.discarded;
    return true;
  }
  if (e.code == kExitUsage) {  // the run rejected its configuration before writing anything
    const std::string why = child_error(read_text(run_log(w.o.out, r)));
    std::lock_guard<std::mutex> lock(w.mu);
    w.halt = true;
    if (w.usage_error.empty()) w.usage_error = "run " + r.id + " (" + shell_line(argv) + "): " + why;
    return true;
  }
  const nlohmann::json rec = run_record(w, r, argv, e, fs::is_regular_file(run_dir(w.o.out, r) + "/metrics.json"));
  run_record_write(w.o.out, r, rec);
  const std::string status = rec["status"];
  ++w.done;
  if (status == "failed") ++w.failed;
  if (status == "stopped") ++w.stopped;
  std::lock_guard<std::mutex> lock(w.mu);
  if (status != "ok")
    std::cerr << "sabench: run " << r.id << " " << status << ": " << rec["error"].get<std::string>()
              << " (log: " << run_log(w.o.out, r) << ")\n";
  return true;
}

// A worker thread: runs until none is left, a signal or a halt. Every failure in it reaches the
// main thread (an exception escaping a thread would end the process in std::terminate).
void pool_worker(SweepPool& w) {
  try {
    while (!g_signal && !w.halt) {
      const size_t i = w.next++;
      if (i >= w.pending.size() || !run_one(w, *w.pending[i])) break;
    }
  } catch (const std::exception& e) {
    std::lock_guard<std::mutex> lock(w.mu);
    if (w.worker_error.empty()) w.worker_error = e.what();
    w.halt = true;
  }
  --w.workers_left;
}

// Runs the pool with `jobs` workers, showing progress; on a signal stops the children, and kills
// those that do not stop within 5 s.
void pool_run(SweepPool& w, int jobs) {
  Progress bar(static_cast<double>(w.pending.size()), w.o.shard.all() ? w.s.name : w.s.name + " " + w.o.shard.str(),
               "runs", w.o.quiet);
  const auto progress = [&](int running) {
    std::string detail = std::to_string(running) + " running";
    if (w.failed) detail = std::to_string(w.failed) + " failed, " + detail;
    bar.update(w.done, detail);
  };
  w.workers_left = w.pending.empty() ? 0 : jobs;
  std::vector<std::thread> threads;
  for (int k = 0; k < jobs && !w.pending.empty(); ++k) threads.emplace_back(pool_worker, std::ref(w));
  double stop_sent = -1;
  while (w.workers_left > 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    int running;
    {
      std::lock_guard<std::mutex> lock(w.mu);
      if (g_signal && stop_sent < 0) {
        for (pid_t p : w.active) child_stop(p);
        stop_sent = now_s();
      } else if (g_signal && now_s() - stop_sent > 5) {
        for (pid_t p : w.active) kill(-p, SIGKILL);  // a child that does not stop in 5 s
      }
      running = static_cast<int>(w.active.size());
    }
    progress(running);
  }
  for (auto& t : threads) t.join();
  progress(0);
  bar.finish();
}

}  // namespace

SweepOutcome sweep_run(const SweepFile& s, const SweepOptions& o) {
  const double t0 = now_s();
  SweepOutcome out;
  const std::vector<RunSpec> runs = sweep_runs(s);
  out.total = static_cast<int>(runs.size());
  // Refusals that need no child first (another sweep's directory, a file), then every run's
  // configuration, and only then the first side effect.
  DirLock dir_lock = sweep_dir_lock(o.out);  // a second sweep into the same directory is refused at once
  sweep_dir_check(o.out, s, runs, o.fresh);
  jobs_warn(s, o, static_cast<size_t>(std::count_if(runs.begin(), runs.end(), [&](const RunSpec& r) {
              return o.shard.has(r.index);
            })));
  if (o.check) sweep_check(s, o);
  const bool created = !fs::exists(fs::symlink_status(o.out));
  auto scenes = sweep_dir_open(o.out, s, runs, o.fresh, dir_lock);  // the resumed runs' scenes

  SweepPool w(s, o, pending_runs(runs, o, out));
  w.scenes = std::move(scenes);
  const SignalScope signals;
  pool_run(w, worker_count(s, o, w.pending.size()));

  out.ran = w.done - w.failed;
  out.failed = w.failed;
  out.stopped = w.stopped;
  out.discarded = w.discarded;
  out.signal = g_signal;
  out.usage_error = w.usage_error;
  if (!w.worker_error.empty()) {
    sweep_results_write(o.out);  // the runs finished so far stay usable
    throw RuntimeError("the sweep stopped: " + w.worker_error + " (" + std::to_string(w.done) + " runs recorded in " +
                       o.out + "; rerunning the command continues)");
  }
  if (!w.changed_error.empty()) {
    sweep_results_write(o.out);  // the runs finished so far stay usable
    throw InputError("sweep: " + w.changed_error + "; " + std::to_string(w.done) + (w.done == 1 ? " run" : " runs") +
                     " finished before " + (w.done == 1 ? "is" : "are") + " kept in " + o.out +
                     ". Restore the file and rerun the command to resume, or pass --fresh to run the sweep " +
                     "again with the file as it is now");
  }
  if (!out.usage_error.empty() && created && w.done == 0) {
    // Exit 2 writes nothing: a directory this sweep made for runs that all refused their config goes.
    std::error_code ec;
    fs::remove_all(o.out, ec);
    out.wall_s = now_s() - t0;
    return out;
  }
  sweep_results_write(o.out);
  out.wall_s = now_s() - t0;
  return out;
}

}  // namespace sa
