#pragma once
// The experiment as a plug point. An experiment (spray/, grasp/) registers an ExperimentDef: its
// name (the subcommand and the config's experiment), its schema, its command-line shorthands and
// how to make a job from checked settings. One lifecycle, experiment_run, runs every experiment:
// the renderer, the check gate, the output directory, the video, progress, the trial loop, the
// trajectory digest and the commit. What every experiment's config has: the arbiter (mode), the
// scene, the control period, the trials, the solver and the renders; an experiment's schema is
// these, its own keys and every registered arbiter's, with its defaults for the shared ones.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/solver.hpp"
#include "episode/episode.hpp"
#include "render/offscreen.hpp"
#include "render/video.hpp"
#include "util/config.hpp"
#include "util/keys.hpp"
#include "util/output_dir.hpp"

namespace sa {

struct RenderParams {
  bool enabled = true;
  int width = 640, height = 480;
  std::string camera = "overview";
};

struct CommonParams {
  std::string mode;   // the arbiter
  std::string scene;  // a scene name (scenes/NAME.xml) or an MJCF path
  double dt = 0.02;   // control period, s (the paper's 50 Hz)
  int trials = 1;     // run.trials: what a trial is, and its seed, is the experiment's
  SolverParams solver;
  RenderParams render;
};
void common_keys(KeyVisitor& v, CommonParams& p);

class ExperimentTrial;

// What a run shows and records besides its results (command-line flags, not config keys: they
// change no result).
struct RunView {
  bool progress = false;    // progress on stderr (util/progress.hpp)
  bool trial_lines = true;  // each trial's line on stdout (ExperimentJob::trial_line): the command line's
  std::string video;        // FILE.mp4: a video of the (first) episode at 25 frames per simulated second
  // After each trial's files: the trial (its record, in memory), e.g. for the Python package.
  std::function<void(int i, const ExperimentTrial& t)> on_trial = {};
  // After every control cycle; what it throws ends the run as a failure does (the Python module: a
  // signal Python handles, KeyboardInterrupt, at once rather than after the run).
  std::function<void()> on_cycle = {};
};

// The video of an episode: a frame from the render camera every 1/25 s of simulated time, with
// the experiment's markers, encoded by ffmpeg (render/video.hpp). Where it goes follows the rule of
// every output path (util/output_dir.hpp): a bare name, or a path inside --out, is part of the
// run's output (written with its other files, all or nothing); any other path must end in .mp4 and
// be new or a video sabench wrote. Checked, with ffmpeg on PATH and the frame size, before the run
// starts (the check constructor), so nothing runs that would fail at the end.
class EpisodeVideo {
 public:
  // The check: out_dir is --out ("" under --check without it).
  EpisodeVideo(const std::string& out_dir, const std::string& path, const RenderParams& p);
  // The video itself, into out or beside it.
  EpisodeVideo(const OutputDir& out, const std::string& path, OffscreenRenderer* renderer, const RenderParams& p);
  bool on() const { return writer_ != nullptr; }
  // After a cycle's physics: a frame if one is due at the simulated time of d.
  void frame(const mjData* d, const std::vector<Marker>& markers = {});
  void close();
  // A video outside --out moves into place only with the run's results (after out.commit()).
  void commit();

 private:
  OffscreenRenderer* renderer_ = nullptr;
  std::string camera_;
  std::unique_ptr<OutputFile> file_;  // outside --out: written beside it, as a whole
  std::unique_ptr<VideoWriter> writer_;
};

// What every run's metrics.json says about itself (docs/fields.md "metrics.json"): the version of
// the records' layout (raised when a field of metrics.json, cycles.csv, trial_<n>.csv or
// commands_<n>.csv changes meaning or goes), what the binary is (util/build_info.hpp: version, git
// revision, whether the tree had local changes, libraries) and the effective config. Sweeps leave
// "sabench" and "schema_version" out of runs.csv, so it stays byte-identical from one revision to
// the next; their summary_timing.json has the machine context. experiment_run records it.
inline constexpr int kRecordSchemaVersion = 1;
void record_identity(nlohmann::json& metrics, const Settings& s);

// The common keys, `own`, and every arbiter's.
Schema experiment_schema(const std::function<void(KeyVisitor&)>& own);

// One trial: an experiment's plug points composed around an Episode, run once.
class ExperimentTrial {
 public:
  virtual ~ExperimentTrial() = default;
  // on_cycle as Episode::run's.
  virtual void run(const std::function<void(const Cycle&)>& on_cycle) = 0;
  // For the video, after a cycle's physics: the simulated state and the experiment's markers.
  virtual const mjData* data() const = 0;
  virtual std::vector<Marker> markers() const { return {}; }
  // The trial's per-cycle record (its cycles.csv or trial_<n>.csv).
  virtual const Recorder& recorder() const = 0;
};

// One run of an experiment: the scene and the params, read once from the settings, its trials
// and what their results add up to. experiment_run calls, in order: trial(0) (before anything is
// written: building it checks what a trial needs), then for each trial before, run, after; then
// finish.
class ExperimentJob {
 public:
  virtual ~ExperimentJob() = default;
  virtual const mjModel* model() const = 0;
  virtual const CommonParams& common() const = 0;
  virtual double trial_cycles() const = 0;  // a trial's cycles at most, for progress
  virtual std::unique_ptr<ExperimentTrial> trial(int i) = 0;
  virtual void before(int i, ExperimentTrial& t, OffscreenRenderer* r) {
    (void)i;
    (void)t;
    (void)r;
  }
  // The trial's files into out and its result kept; returns its trajectory for the run's digest
  // (its record without the clocks: any change of any cycle changes the digest).
  virtual std::string after(int i, ExperimentTrial& t, OutputDir& out, OffscreenRenderer* r) = 0;
  // The line experiment_run prints on stdout after after(i) (RunView::trial_lines), "" for none:
  // what trial i did, in a sentence.
  virtual std::string trial_line(int i) const {
    (void)i;
    return "";
  }
  virtual bool stop() const { return false; }  // no further trials (one became unstable)
  // After the last trial: the run's files besides metrics.json into out, and its metrics.
  virtual nlohmann::json finish(OutputDir& out, OffscreenRenderer* r) = 0;
  // Why the run's results are not whole (an unstable simulation), "" if they are: the results are
  // written, and the command line exits non-zero with this.
  virtual std::string failure() const { return ""; }
};

// A command-line shorthand: --flag VALUE sets `key` to VALUE (and the assignments in `also`); it
// wins over the config file, and a --set giving one of those keys another value is refused.
struct ExperimentFlag {
  const char* flag;  // "--log"
  const char* help;
  const char* key;                     // "operator.log"
  std::vector<std::string> also = {};  // e.g. operator.source="replay"
  bool existing_file = false;          // VALUE must be an existing regular file
  const char* excludes = nullptr;      // a flag of this experiment it cannot go with
};

// A registered experiment (util/registry.hpp): its name is its subcommand and a sweep's
// `experiment`.
struct ExperimentDef {
  static constexpr const char* kKind = "experiment";
  const char* name;
  const char* help;  // the subcommand's line
  Schema (*schema)();
  // Checks the settings against everything the trials share (the scene, the derived defaults);
  // check_only: nothing is made that only a run needs (no probe runs).
  std::unique_ptr<ExperimentJob> (*make)(Settings& s, std::uint64_t seed, bool check_only);
  // The line printed after a run, from its metrics.
  std::string (*summary)(const nlohmann::json& metrics, const std::string& out_dir);
  std::vector<ExperimentFlag> flags = {};
  // The config a run takes, from the one given (null: as given): grasping's replay adds the keys
  // its command log was recorded under.
  Config (*given)(const Config& c) = nullptr;
  // The files a run writes into --out, for the subcommand's help (docs/fields.md has their fields).
  const char* writes = "metrics.json";
};

// Every registered experiment, by name; null if none is named so.
const std::vector<ExperimentDef>& experiment_defs();
const ExperimentDef* experiment_find(const std::string& name);

struct ExperimentResult {
  nlohmann::json metrics;  // null under check_only
  std::string failure;     // ExperimentJob::failure
};

// Runs experiment `def` with settings checked against its schema into out_dir (all or nothing,
// util/output_dir.hpp). Everything the run needs is checked before anything is written; with
// check_only it stops there. Throws InputError for bad input, RuntimeError for output failures.
// view: progress on stderr, a video of the first trial.
ExperimentResult experiment_run(const ExperimentDef& def, Settings& s, std::uint64_t seed, const std::string& out_dir,
                                bool check_only = false, const RunView& view = {});
// The same by name (std::logic_error for an unregistered one): for tests and sweeps.
ExperimentResult experiment_run(const std::string& name, Settings& s, std::uint64_t seed, const std::string& out_dir,
                                bool check_only = false, const RunView& view = {});

// The renderer for p, made before anything runs so that a missing camera, a size beyond the
// scene's off-screen buffer (InputError) or an OpenGL context that cannot be had (RuntimeError)
// stop the run before it starts; null when rendering is off. check_only: the camera and size are
// checked, no OpenGL context is made, null.
std::unique_ptr<OffscreenRenderer> renderer_open(const mjModel* m, const RenderParams& p, bool check_only = false);

}  // namespace sa
