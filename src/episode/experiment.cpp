#include "episode/experiment.hpp"

#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "arbiter/arbiter.hpp"
#include "robot/scene.hpp"
#include "util/build_info.hpp"
#include "util/clock.hpp"
#include "util/error.hpp"
#include "util/hash.hpp"
#include "util/progress.hpp"
#include "util/registry.hpp"

namespace sa {

void record_identity(nlohmann::json& metrics, const Settings& s) {
  const BuildInfo& b = build_info();
  nlohmann::json id = {{"version", b.version},
                       {"git_revision", b.git_revision},
                       {"build_type", b.build_type},
                       {"compiler", b.compiler},
                       {"mujoco", b.mujoco},
                       {"ipopt", b.ipopt},
                       {"nlopt", b.nlopt}};
  id["git_dirty"] = b.git_dirty ? nlohmann::json(*b.git_dirty) : nlohmann::json();  // null: unknown
  metrics["schema_version"] = kRecordSchemaVersion;
  metrics["sabench"] = id;
  metrics["config"] = s.effective();
}

void common_keys(KeyVisitor& v, CommonParams& p) {
  v.choice(p.mode, {"mode", "", "the arbiter: how h_t, phi_t, e_{0:t} and the task's policy become u_t"},
           arbiter_names());
  v.text(p.scene, {"scene", "", "a scene name (scenes/NAME.xml) or the path of an MJCF file"});
  v.number(p.dt, {"run.dt", "s", "control period; a whole multiple of the scene's timestep"}, Range{1e-3, 1});
  v.integer(p.trials,
            {"run.trials", "1", "trials in the run (what a trial is, and its seed, is the experiment's: docs/)"},
            Range{1, 100000});
  solver_keys(v, p.solver);
  v.flag(p.render.enabled, {"render.enabled", "", "render the scene at the end into scene.png"});
  v.integer(p.render.width, {"render.width", "px", "width of rendered images"}, Range{16, 1920});
  v.integer(p.render.height, {"render.height", "px", "height of rendered images"}, Range{16, 1080});
  v.text(p.render.camera, {"render.camera", "", "the scene's camera to render from"});
}

Schema experiment_schema(const std::function<void(KeyVisitor&)>& own) {
  Schema s;
  s.add(own);
  for (const ArbiterDef& d : arbiter_defs()) s.add(d.keys);
  return s;
}

std::unique_ptr<OffscreenRenderer> renderer_open(const mjModel* m, const RenderParams& p, bool check_only) {
  if (!p.enabled) return nullptr;
  offscreen_check(m, p.width, p.height, p.camera);  // InputError naming the scene, camera or size
  if (check_only) return nullptr;
  return std::make_unique<OffscreenRenderer>(m, p.width, p.height);
}

namespace {

// Where --video goes relative to --out: "" when outside it, else the path inside it.
std::string video_inside(const std::string& out_dir, const std::string& path) {
  if (path.find('/') == std::string::npos) return path;  // a bare name: into --out
  return out_dir.empty() ? "" : path_inside(out_dir, path);
}

}  // namespace

EpisodeVideo::EpisodeVideo(const std::string& out_dir, const std::string& path, const RenderParams& p) {
  if (path.empty()) return;
  if (p.width % 2 || p.height % 2)
    throw InputError("--video: render.width x render.height = " + std::to_string(p.width) + "x" +
                     std::to_string(p.height) + ": a video needs an even width and height");
  if (const std::string in = video_inside(out_dir, path); in.empty()) {
    output_file_check(path, kMp4Format, "--video");
  } else {
    output_path_check((std::filesystem::path(out_dir) / in).string(), "--video '" + path + "'",
                      /*sibling=*/false);
    if (std::filesystem::path(in).extension() != kMp4Format.ext)
      throw InputError("--video '" + path +
                       "': expected a file name ending in .mp4 (sabench writes an MP4 video there)");
  }
  ffmpeg_check("--video '" + path + "'");
  // What --check must know too: the file system takes the file (not under /proc, not read-only).
  if (video_inside(out_dir, path).empty()) output_writable_check(path, "--video", /*file=*/true);
}

EpisodeVideo::EpisodeVideo(const OutputDir& out, const std::string& path, OffscreenRenderer* renderer,
                           const RenderParams& p)
    : renderer_(renderer), camera_(p.camera) {
  if (path.empty()) return;
  std::string file;
  if (const std::string in = video_inside(out.final_path(), path); !in.empty()) {
    file = out.file(in);
    std::error_code ec;
    std::filesystem::create_directories(std::filesystem::path(file).parent_path(), ec);  // o/videos/v.mp4
  } else {
    file_ = std::make_unique<OutputFile>(path, kMp4Format, "--video");
    file = file_->tmp();
  }
  writer_ = std::make_unique<VideoWriter>(file, p.width, p.height, 25, path);
}

void EpisodeVideo::frame(const mjData* d, const std::vector<Marker>& markers) {
  if (writer_ && writer_->due(d->time)) writer_->write(renderer_->render(d, camera_, markers, /*shadows=*/false));
}

void EpisodeVideo::close() {
  if (writer_) writer_->close();
  writer_.reset();
}

void EpisodeVideo::commit() {
  if (file_) file_->commit();
}

const std::vector<ExperimentDef>& experiment_defs() { return Registry<ExperimentDef>::all(); }

const ExperimentDef* experiment_find(const std::string& name) { return Registry<ExperimentDef>::find(name); }

ExperimentResult experiment_run(const ExperimentDef& def, Settings& s, std::uint64_t seed, const std::string& out_dir,
                                bool check_only, const RunView& view) {
  const double t_start = wall_s();
  const std::unique_ptr<ExperimentJob> job = def.make(s, seed, check_only);
  const CommonParams& p = job->common();
  RenderParams rp = p.render;
  rp.enabled = rp.enabled || !view.video.empty();
  const auto renderer = renderer_open(job->model(), rp, check_only);
  std::unique_ptr<ExperimentTrial> first = job->trial(0);
  const EpisodeVideo video_checked(out_dir, view.video, rp);
  if (check_only) return {};
  // The scene as it compiled for this run: a sweep resumed after the scene file changed, or a merge
  // of runs of two scene files, is refused by it (harness/sweep_dir.hpp run_scene).
  // Taken before the trials run, from the model as the job made it.
  const nlohmann::json inputs = {{"scene", p.scene}, {"scene_digest", scene_digest(job->model())}};

  OutputDir out(out_dir);
  EpisodeVideo video(out, view.video, renderer.get(), rp);
  const double cycles = job->trial_cycles();
  Progress bar(cycles * p.trials, std::string(def.name) + " " + p.mode, "cycles", !view.progress);
  std::string trajectories;
  std::unique_ptr<ExperimentTrial> trial = std::move(first);  // trial 0: the one built to check the job
  for (int i = 0; i < p.trials && !(i > 0 && job->stop()); ++i) {
    if (i > 0) {
      trial.reset();  // one trial's plug points at a time
      trial = job->trial(i);
    }
    job->before(i, *trial, renderer.get());
    trial->run([&](const Cycle& c) {
      bar.update(i * cycles + c.k + 1);
      if (i == 0 && video.on()) video.frame(trial->data(), trial->markers());
      if (view.on_cycle) view.on_cycle();
    });
    bar.update((i + 1) * cycles);
    if (i == 0) video.close();
    trajectories += job->after(i, *trial, out, renderer.get());
    if (view.trial_lines)
      if (const std::string line = job->trial_line(i); !line.empty()) std::cout << line << "\n" << std::flush;
    if (view.on_trial) view.on_trial(i, *trial);
  }
  bar.finish();
  ExperimentResult r{job->finish(out, renderer.get()), job->failure()};
  r.metrics["experiment"] = def.name;
  r.metrics["method"] = arbiter_method(s);      // the mode and its variant, as the figures label it
  r.metrics["acts"] = arbiter_acts(p.mode);     // the name of its activity signal, for the report's words
  r.metrics["strength"] = arbiter_strength(s);  // how strongly its mechanism was set to act, for the fronts
  r.metrics["cycles_digest"] = hash_hex(trajectories);
  record_identity(r.metrics, s);  // schema version, sabench version and revision, effective config
  r.metrics["inputs"] = inputs;
  r.metrics["run_time_s"] = wall_s() - t_start;
  write_text(out.file("metrics.json"), r.metrics.dump(2) + "\n");
  out.commit();
  video.commit();
  return r;
}

ExperimentResult experiment_run(const std::string& name, Settings& s, std::uint64_t seed, const std::string& out_dir,
                                bool check_only, const RunView& view) {
  const ExperimentDef* def = experiment_find(name);
  if (!def) throw std::logic_error("no experiment " + name);
  return experiment_run(*def, s, seed, out_dir, check_only, view);
}

}  // namespace sa
