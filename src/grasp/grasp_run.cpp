#include "grasp/grasp_run.hpp"

#include <bit>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "render/offscreen.hpp"
#include "robot/actuation.hpp"
#include "util/error.hpp"
#include "util/output_dir.hpp"
#include "util/png.hpp"
#include "util/stats.hpp"

namespace sa {

namespace {

constexpr unsigned kTableBit = 1u << 29;
constexpr unsigned kObstacleBit = 1u << 30;
constexpr unsigned kObjectBits = (1u << 29) - 1;


}  // namespace

GraspOptions grasp_options_from_config(Config& c) {
  GraspOptions o;
  o.scene = c.get("grasp.scene", o.scene.c_str());
  o.mode = mode_parse(c.get("grasp.mode", std::string("direct"), {"direct", "modulation"}));
  o.n_objects = c.get("grasp.objects", o.n_objects, Range{1, 29});
  std::vector<std::string> order;
  {
    // A list of colour names; the config has no string-array getter, so it is read as one
    // comma-separated string: "red,green,blue".
    std::string joined;
    for (const auto& s : o.order) joined += (joined.empty() ? "" : ",") + s;
    const std::string v = c.get("grasp.order", joined.c_str());
    std::stringstream ss(v);
    for (std::string p; std::getline(ss, p, ',');)
      if (!p.empty()) order.push_back(p);
    if (order.empty()) throw InputError("grasp.order '" + v + "': expected colours such as \"red,green,blue\"");
  }
  o.order = order;
  o.time_limit = c.get("grasp.time_limit", o.time_limit, kPositive);
  o.dt = c.get("grasp.dt", o.dt, Range{0.002, 0.2});
  o.gain = c.get("grasp.gain", o.gain, kPositive);
  o.u_max = c.get("grasp.u_max", o.u_max, kPositive);
  o.omega_max = c.get("grasp.omega_max", o.omega_max, kPositive);
  o.source = c.get("grasp.source", o.source, {"simulated", "replay", "joystick"});
  o.log = c.get("grasp.log", "");
  if (o.source == "replay" && o.log.empty())
    throw InputError("grasp.source = replay needs grasp.log = \"FILE.csv\" (a command log)");
  o.joystick.device = c.get("grasp.joystick.device", o.joystick.device.c_str());
  const auto axes = c.get("grasp.joystick.axes", std::vector<double>{1, 0, 4}, Range{0, 15}, 3);
  const auto signs = c.get("grasp.joystick.signs", std::vector<double>{-1, -1, -1}, Range{-1, 1}, 3);
  for (int i = 0; i < 3; ++i) {
    o.joystick.axes[i] = static_cast<int>(axes[i]);
    o.joystick.signs[i] = signs[i];
  }
  o.joystick.grip_button = c.get("grasp.joystick.grip_button", o.joystick.grip_button, Range{0, 255});
  o.joystick.end_button = c.get("grasp.joystick.end_button", o.joystick.end_button, Range{0, 255});
  o.grasp_radius = c.get("grasp.grasp_radius", o.grasp_radius, kPositive);
  o.v_rest = c.get("grasp.v_rest", o.v_rest, kPositive);
  o.probe_far = c.get("grasp.probe_far", o.probe_far, kPositive);
  o.cycles_csv = c.get("grasp.cycles_csv", o.cycles_csv, {"all", "first", "none"});
  o.render = c.get("grasp.render", o.render);
  o.render_width = c.get("grasp.render_width", o.render_width, Range{16, 1920});
  o.render_height = c.get("grasp.render_height", o.render_height, Range{16, 1080});
  o.camera = c.get("grasp.camera", o.camera.c_str());
  o.op = operator_params_from_config(c);
  o.joystick.pad.v_max = o.op.v_max;
  o.joystick.pad.dead_zone = o.op.dead_zone;
  o.map.spacing = c.get("grasp.map.spacing", o.map.spacing, Range{0.003, 0.2});
  o.map.bin = c.get("grasp.map.bin", o.map.bin);
  o.map.patch_radius = c.get("grasp.map.patch_radius", o.map.patch_radius, kNonNegative);
  o.map.moved = c.get("grasp.map.moved", o.map.moved, kPositive);
  Modulation mod;
  mod.beta = Modulation::Beta::Kernel;
  mod.beta_0 = -0.05;
  mod.sigma = 0.02;
  mod.cutoff = 0.06;
  o.mod = modulation_from_config(c, "modulation", mod);
  return o;
}

std::string cycle_csv_header() {
  return "t,phase,target,predicted,held_obj,placed,tcp_x,tcp_y,tcp_z,v_x,v_y,v_z,grip,h_x,h_y,h_z,u_x,u_y,u_z,"
         "gA_x,gA_y,gA_z,obj_x,obj_y,obj_z,obj_speed,yaw_goal,clearance,n_points,contacts,iterations,status,held,cost,setup_s,solve_s";
}

std::string cycle_csv(const std::vector<CycleRow>& rows, bool timing) {
  std::ostringstream os;
  os.precision(9);
  std::string header = cycle_csv_header();
  if (!timing) header = header.substr(0, header.rfind(",setup_s"));
  os << header << '\n';
  for (const CycleRow& r : rows) {
    os << r.t << ',' << r.phase << ',' << r.target << ',' << r.predicted << ',' << r.held_obj << ',' << r.placed;
    for (const Vec3* v : {&r.tcp, &r.v}) os << ',' << (*v).x() << ',' << (*v).y() << ',' << (*v).z();
    os << ',' << (r.grip ? 1 : 0);
    for (const Vec3* v : {&r.h, &r.u, &r.g_A, &r.target_pos}) os << ',' << (*v).x() << ',' << (*v).y() << ',' << (*v).z();
    os << ',' << r.target_speed << ',' << r.yaw_goal << ',' << r.clearance << ',' << r.n_points << ',' << r.contacts << ',' << r.iterations
       << ',' << r.status << ',' << (r.held ? 1 : 0) << ',' << r.cost;
    if (timing) os << ',' << r.setup_s << ',' << r.solve_s;
    os << '\n';
  }
  return os.str();
}

GraspEnv::GraspEnv(const GraspOptions& o, Config& c)
    : o_(o), m_(scene_load(o.scene)), scene_(grasp_scene_make(m_.get())), arm_(arm_make(m_.get())) {
  home_ = arm_home(m_.get(), arm_);
  task_ = std::make_unique<GraspTask>(arm_, scene_.tcp_site, home_, c);
  // A solve cut short by the thread-CPU time limit ends wherever the CPU got to: the trial would
  // depend on the machine's load. The grasp run is limited by iterations only (solver.max_iter).
  if (!c.has("solver.time_limit")) c.set("solver.time_limit=1e9");
  solver_ = solver_make(c);
  const std::vector<int> all = object_order(scene_, o.order);
  if (o.n_objects > static_cast<int>(all.size()))
    throw InputError("grasp.objects = " + std::to_string(o.n_objects) + ": the order " +
                     "names only " + std::to_string(all.size()) + " objects of the scene");
  order_.assign(all.begin(), all.begin() + o.n_objects);
  if (std::abs(m_->opt.timestep * std::round(o.dt / m_->opt.timestep) - o.dt) > 1e-9)
    throw InputError("grasp.dt = " + std::to_string(o.dt) + ": expected a multiple of the scene's timestep " +
                     std::to_string(m_->opt.timestep));
}

GraspTrial::GraspTrial(GraspEnv& env, CommandSource& src, int trial, std::uint64_t seed)
    : env_(env),
      src_(src),
      s_(env.scene()),
      d_(data_make(env.model())),
      kin_(arm_kin_make(env.arm())),
      map_(env.scene(), env.options().map),
      history_(0, env.options().mod.cutoff) {
  scene_reset(env.model(), d_.get(), "home");
  env.solver().reset();
  env.task().smooth.reset(env.home());
  d_->ctrl[s_.gripper_act] = s_.grip_open;
  arm_forward(env.arm(), kin_, env.home());
  R_home_ = arm_site_rot(kin_, s_.tcp_site);
  yaw_ref_ = gripper_yaw(R_home_);
  view_.objects.resize(s_.objects.size());
  view_.object_rot.resize(s_.objects.size());
  view_.placed.assign(s_.objects.size(), 0);
  for (const char* g : {"gripper_a_tip", "gripper_b_tip", "gripper_c_tip", "gripper_palm"})
    probe_geoms_.push_back(scene_id(env.model(), mjOBJ_GEOM, g));
  r_.trial = trial;
  r_.seed = seed;
  r_.objects_target = static_cast<int>(env.order().size());
  rows_.reserve(static_cast<std::size_t>(env.options().time_limit / env.options().dt) + 2);
  commands_.reserve(rows_.capacity());
}

int GraspTrial::predict() const {
  if (held_obj_ >= 0) return held_obj_;
  const Vec3 tcp = arm_site_pos(kin_, s_.tcp_site);
  int best = -1;
  double best_d = 1e9;
  // The paper's rule: the closest object, among those still to be cleared. An object that did
  // not come to rest in the bin is still to be cleared wherever it is (on the rim, on the
  // floor of the bin but not counted): skipping it would make the operator's own target repel
  // the gripper when the operator goes back for it.
  for (std::size_t k = 0; k < s_.objects.size(); ++k) {
    if (view_.placed[k]) continue;
    const double dist = (view_.objects[k] - tcp).norm();
    if (dist < best_d) {
      best_d = dist;
      best = static_cast<int>(k);
    }
  }
  return best;
}

unsigned GraspTrial::scan_contacts(int exempt, int& held) {
  unsigned mask = 0;
  // Finger A on one side and B or C on the other, per object.
  unsigned side_a = 0, side_bc = 0;
  for (int i = 0; i < d_->ncon; ++i) {
    const mjContact& con = d_->contact[i];
    if (con.dist > 0) continue;  // within margin, not touching
    int rg = con.geom1, og = con.geom2;
    if (!s_.robot_geom[rg]) std::swap(rg, og);
    if (!s_.robot_geom[rg] || s_.robot_geom[og]) continue;  // no robot geom, or robot with itself
    const int k = object_of_geom(s_, og);
    if (k >= 0) {
      if (s_.pad_geom[rg] == 1) side_a |= 1u << k;
      if (s_.pad_geom[rg] == 2) side_bc |= 1u << k;
      const bool grasping = k == exempt && s_.robot_geom[rg] == 2;
      if (!grasping) mask |= 1u << k;
    } else if (og == s_.table_geom) {
      mask |= kTableBit;
    } else {
      mask |= kObstacleBit;
    }
  }
  const unsigned both = side_a & side_bc;
  if (both) held = std::countr_zero(both);
  return mask;
}

void GraspTrial::finish(const std::string& reason) {
  if (ended_) return;
  ended_ = true;
  r_.stop_reason = reason;
  r_.sim_time = d_->time;
  r_.completed = reason == "completed";
  // A trial that did not finish counts with the time limit, however it ended.
  r_.completion_time = r_.completed ? d_->time : env_.options().time_limit;
  const double n = std::max(1, r_.cycles);
  r_.iterations_mean = iter_sum_ / n;
  r_.setup_s_mean = setup_sum_ / n;
  r_.solve_s_mean = solve_sum_ / n;
}

bool GraspTrial::step() {
  if (ended_) return false;
  const GraspOptions& o = env_.options();
  const mjModel* m = env_.model();
  const Arm& arm = env_.arm();
  GraspTask& task = env_.task();
  const double t = d_->time;
  const double dt = o.dt;

  const Vec7 x_t = arm_q(arm, d_.get());
  arm_forward(arm, kin_, x_t);
  const Vec3 phi = arm_site_pos(kin_, s_.tcp_site);
  const Mat3 R_now = arm_site_rot(kin_, s_.tcp_site);
  map_.update(d_.get());

  // What the operator sees.
  view_.t = t;
  view_.tcp = phi;
  view_.tcp_yaw = gripper_yaw(R_now);
  for (std::size_t k = 0; k < s_.objects.size(); ++k) {
    view_.objects[k] = object_pos(s_, d_.get(), static_cast<int>(k));
    view_.object_rot[k] = object_rot(s_, d_.get(), static_cast<int>(k));
  }
  const int target = src_.target();
  double clearance = map_.clearance(phi, target, o.probe_far);
  for (int g : probe_geoms_)
    clearance = std::min(clearance, map_.clearance(Eigen::Map<const Vec3>(d_->geom_xpos + 3 * g), target, o.probe_far));
  view_.clearance = clearance;

  GripCommand gc;
  if (!src_.next(view_, gc)) {
    finish("source_ended");
    return false;
  }
  commands_.push_back({t, gc.v, gc.grip});

  CycleRow row;
  row.t = t;
  row.tcp = phi;
  row.v = gc.v;
  row.grip = gc.grip;
  row.phase = src_.phase();
  row.target = target;
  if (target >= 0) {
    row.target_pos = view_.objects[target];
    row.target_speed = object_speed(s_, d_.get(), target);
  }
  row.clearance = clearance;
  const int predicted = o.mode == Mode::Modulation ? predict() : -1;
  row.predicted = predicted;

  // Setup phase: h_t, u_t, the goals.
  CycleReport rep;
  const Command cmd = cycle_run(task.problem, env_.solver(), x_t, dt, [&] {
    if (!gc.v.allFinite()) return false;
    const Vec3 h = phi + o.gain * dt * gc.v;
    if (o.mode == Mode::Modulation) map_.fill(history_, predicted);
    Vec3 u = control_input(o.mode, o.mod, history_, h, phi);
    if (u.norm() > o.u_max) u *= o.u_max / u.norm();
    Mat3 R_goal = R_home_;
    if (o.mode == Mode::Modulation) {
      if (held_obj_ >= 0)
        R_goal = gripper_down(gripper_yaw(R_now));  // keep the grasp while carrying
      else if (predicted >= 0)
        R_goal = grasp_rotation(s_.objects[predicted], object_rot(s_, d_.get(), predicted), gripper_yaw(R_now), yaw_ref_);
    }
    // Rate-limited in both modes: the position goal is relative to where the effector is
    // (phi_t + u_t), so a position error the solver accepts to meet a large orientation error
    // is never corrected; a goal omega_max dt away is met by the wrist alone.
    R_goal = rotation_step(R_now, R_goal, o.omega_max * dt);
    task.set_goal(phi + u, R_goal);
    task.problem.prepare();
    row.h = h;
    row.u = u;
    row.g_A = u - g_H(o.mod, h, phi);
    row.yaw_goal = gripper_yaw(R_goal);
    return true;
  }, rep);
  task.smooth.push(cmd.x);
  row.n_points = o.mode == Mode::Modulation ? history_.size() : 0;

  // Physics: first-order hold from x_t to the command over the cycle.
  d_->ctrl[s_.gripper_act] = gc.grip ? s_.grip_closed : s_.grip_open;
  const Vec7 qd = (cmd.x - x_t) / dt;
  const int substeps = static_cast<int>(std::lround(dt / m->opt.timestep));
  int exempt = held_obj_;
  if (exempt < 0) {
    double best = o.grasp_radius;
    for (std::size_t k = 0; k < s_.objects.size(); ++k) {
      const double dist = (view_.objects[k] - phi).head<2>().norm();
      if (dist < best) {
        best = dist;
        exempt = static_cast<int>(k);
      }
    }
  }
  unsigned mask = 0;
  int held = -1;
  std::string unstable;
  for (int i = 0; i < substeps && unstable.empty(); ++i) {
    actuate_arm(arm, d_.get(), x_t + qd * ((i + 1) * m->opt.timestep), qd);
    mj_step(m, d_.get());
    mask |= scan_contacts(exempt, held);
    if (!scene_nonfinite(m, d_.get()).empty())
      unstable = "simulation unstable: non-finite state at t = " + std::to_string(d_->time) + " s";
    else if (const std::string w = scene_warning(d_.get()); !w.empty())
      unstable = "simulation unstable: " + w + " in the cycle at t = " + std::to_string(t) + " s";  // d_ was reset
  }
  const int was_held = held_obj_;
  held_obj_ = gc.grip ? held : -1;
  (void)was_held;

  // Grasp attempts, counted by the harness whatever the source: a close of the gripper; it
  // failed unless an object was held and lifted 3 cm off the table before the gripper opened.
  if (gc.grip && !prev_grip_) {
    ++r_.grasp_attempts;
    attempt_ok_ = false;
  }
  if (gc.grip && held_obj_ >= 0) {
    const GraspObject& ob = s_.objects[held_obj_];
    if (object_pos(s_, d_.get(), held_obj_).z() > s_.table_z + ob.half.z() + 0.03) attempt_ok_ = true;
  }
  if (!gc.grip && prev_grip_ && !attempt_ok_) ++r_.grasp_failures;
  prev_grip_ = gc.grip;

  // Collisions: contact onsets of arm or gripper with anything but the object being grasped.
  const unsigned onsets = mask & ~prev_contacts_;
  prev_contacts_ = mask;
  r_.collisions_objects += std::popcount(onsets & kObjectBits);
  r_.collisions_table += (onsets & kTableBit) ? 1 : 0;
  r_.collisions_obstacles += (onsets & kObstacleBit) ? 1 : 0;
  if (mask) ++r_.contact_cycles;

  int placed = 0, placed_target = 0;
  for (std::size_t k = 0; k < s_.objects.size(); ++k) {
    // Placed once it came to rest inside the bin; it stays placed while it is inside (objects on
    // top of each other jiggle above v_rest now and then).
    const int kk = static_cast<int>(k);
    const bool inside = object_in_bin(s_, d_.get(), kk, 1e9);
    view_.placed[k] = kk != held_obj_ && (view_.placed[k] ? inside : object_in_bin(s_, d_.get(), kk, o.v_rest));
    placed += view_.placed[k];
  }
  for (int k : env_.order()) placed_target += view_.placed[k];
  r_.objects_placed = placed_target;

  row.held_obj = held_obj_;
  row.placed = placed;
  row.contacts = mask;
  row.iterations = rep.solve.iterations;
  row.status = rep.solve.status;
  row.held = rep.held;
  row.cost = rep.solve.cost;
  row.setup_s = rep.setup_s;
  row.solve_s = rep.solve_s;
  rows_.push_back(row);

  ++r_.cycles;
  iter_sum_ += rep.solve.iterations;
  r_.iterations_max = std::max(r_.iterations_max, rep.solve.iterations);
  setup_sum_ += rep.setup_s;
  solve_sum_ += rep.solve_s;
  r_.setup_s_max = std::max(r_.setup_s_max, rep.setup_s);
  r_.solve_s_max = std::max(r_.solve_s_max, rep.solve_s);
  r_.held_cycles += rep.held ? 1 : 0;
  r_.failed_solves += rep.solve.ok ? 0 : 1;
  r_.bad_input_cycles += rep.bad_input ? 1 : 0;

  if (!unstable.empty()) {
    finish(unstable);
  } else if (placed_target == r_.objects_target) {
    finish("completed");
  } else if (d_->time >= o.time_limit - 1e-9) {
    finish("time_limit");
  } else if (src_.finished()) {
    if (done_since_ < 0) done_since_ = d_->time;
    if (d_->time - done_since_ > 2.0) finish("operator_done");  // objects may still be falling
  }
  if (ended_ && prev_grip_ && !attempt_ok_) ++r_.grasp_failures;
  return !ended_;
}

std::unique_ptr<CommandSource> command_source_make(const GraspEnv& env, std::uint64_t seed) {
  const GraspOptions& o = env.options();
  if (o.source == "replay") return std::make_unique<LogReplay>(command_log_load(o.log), o.dt);
  if (o.source == "joystick") return std::make_unique<JoystickSource>(o.joystick);
  return std::make_unique<SimulatedOperator>(o.op, env.scene(), env.order(), o.dt, seed);
}

namespace {

nlohmann::json result_json(const TrialResult& r) {
  return {{"trial", r.trial},
          {"seed", r.seed},
          {"completed", r.completed},
          {"completion_time_s", r.completion_time},
          {"stop_reason", r.stop_reason},
          {"objects_target", r.objects_target},
          {"objects_placed", r.objects_placed},
          {"collisions", r.collisions()},
          {"collisions_objects", r.collisions_objects},
          {"collisions_table", r.collisions_table},
          {"collisions_obstacles", r.collisions_obstacles},
          {"contact_cycles", r.contact_cycles},
          {"grasp_attempts", r.grasp_attempts},
          {"grasp_failures", r.grasp_failures},
          {"solver",
           {{"cycles", r.cycles},
            {"held_cycles", r.held_cycles},
            {"failed_solves", r.failed_solves},
            {"bad_input_cycles", r.bad_input_cycles},
            {"iterations_mean", r.iterations_mean},
            {"iterations_max", r.iterations_max},
            {"setup_s_mean", r.setup_s_mean},
            {"setup_s_max", r.setup_s_max},
            {"solve_s_mean", r.solve_s_mean},
            {"solve_s_max", r.solve_s_max}}}};
}

nlohmann::json mean_std(const std::vector<double>& v) {
  return {{"mean", stats_mean(v)}, {"std", stats_std(v)}, {"n", v.size()}};
}

Image side_by_side(const Image& a, const Image& b) {
  Image out;
  out.width = a.width + b.width;
  out.height = std::max(a.height, b.height);
  out.rgb.assign(static_cast<std::size_t>(out.width) * out.height * 3, 255);
  for (int y = 0; y < a.height; ++y)
    std::copy_n(a.rgb.begin() + static_cast<std::ptrdiff_t>(y) * a.width * 3, a.width * 3,
                out.rgb.begin() + static_cast<std::ptrdiff_t>(y) * out.width * 3);
  for (int y = 0; y < b.height; ++y)
    std::copy_n(b.rgb.begin() + static_cast<std::ptrdiff_t>(y) * b.width * 3, b.width * 3,
                out.rgb.begin() + (static_cast<std::ptrdiff_t>(y) * out.width + a.width) * 3);
  return out;
}

}  // namespace

void grasp_experiment(const GraspOptions& o, Config& c, int trials, std::uint64_t seed, const std::string& dir) {
  GraspEnv env(o, c);
  c.finish();
  if (o.render) scene_id(env.model(), mjOBJ_CAMERA, o.camera);
  OutputDir out(dir);
  std::unique_ptr<OffscreenRenderer> renderer;
  if (o.render) renderer = std::make_unique<OffscreenRenderer>(env.model(), o.render_width, o.render_height);

  nlohmann::json per_trial = nlohmann::json::array();
  std::vector<double> time, placed, coll, coll_obj, coll_tab, coll_obs, attempts, failures, iters, solve_s;
  int completed = 0;
  std::string unstable;  // the first trial's instability: the results are kept, the exit code says so
  for (int i = 0; i < trials; ++i) {
    const std::uint64_t s = seed + static_cast<std::uint64_t>(i);
    std::unique_ptr<CommandSource> src = command_source_make(env, s);
    GraspTrial trial(env, *src, i + 1, s);
    Image start;
    if (renderer && i == 0) start = renderer->render(trial.data(), o.camera);
    const auto wall0 = std::chrono::steady_clock::now();
    while (trial.step()) {
      if (src->realtime())
        std::this_thread::sleep_until(wall0 + std::chrono::duration<double>(trial.data()->time));
    }
    if (renderer && i == 0) png_write(out.file("scene.png"), side_by_side(start, renderer->render(trial.data(), o.camera)));
    const TrialResult& r = trial.result();
    if (o.cycles_csv == "all" || (o.cycles_csv == "first" && i == 0))
      write_text(out.file("trial_" + std::to_string(i + 1) + ".csv"), cycle_csv(trial.rows()));
    write_text(out.file("commands_" + std::to_string(i + 1) + ".csv"), command_log_format(trial.commands()));
    per_trial.push_back(result_json(r));
    time.push_back(r.completion_time);
    placed.push_back(r.objects_placed);
    coll.push_back(r.collisions());
    coll_obj.push_back(r.collisions_objects);
    coll_tab.push_back(r.collisions_table);
    coll_obs.push_back(r.collisions_obstacles);
    attempts.push_back(r.grasp_attempts);
    failures.push_back(r.grasp_failures);
    iters.push_back(r.iterations_mean);
    solve_s.push_back(r.solve_s_mean);
    completed += r.completed ? 1 : 0;
    if (unstable.empty() && r.stop_reason.rfind("simulation unstable", 0) == 0) unstable = r.stop_reason;
    std::cout << "trial " << (i + 1) << "/" << trials << " (" << mode_name(o.mode) << "): " << r.stop_reason << ", "
              << r.objects_placed << "/" << r.objects_target << " placed, time " << r.completion_time << " s, collisions "
              << r.collisions() << " (" << r.collisions_objects << " objects, " << r.collisions_table << " table, "
              << r.collisions_obstacles << " obstacles/bin), grasps " << r.grasp_attempts << " ("
              << r.grasp_failures << " failed)\n";
  }
  nlohmann::json metrics = {
      {"experiment", "grasp"},
      {"mode", mode_name(o.mode)},
      {"source", o.source},
      {"trials", trials},
      {"seed", seed},
      {"completed", completed},
      {"completion_time_s", mean_std(time)},
      {"objects_placed", mean_std(placed)},
      {"collisions", mean_std(coll)},
      {"collisions_objects", mean_std(coll_obj)},
      {"collisions_table", mean_std(coll_tab)},
      {"collisions_obstacles", mean_std(coll_obs)},
      {"grasp_attempts", mean_std(attempts)},
      {"grasp_failures", mean_std(failures)},
      {"solver_iterations", mean_std(iters)},
      {"solve_s", mean_std(solve_s)},
      {"paper_completion_time_s",
       {{"direct", {{"mean", 31.6}, {"std", 3.0}}}, {"modulation", {{"mean", 17.6}, {"std", 1.2}}}, {"n", 5}}},
      {"per_trial", per_trial}};
  write_text(out.file("metrics.json"), metrics.dump(2) + "\n");
  write_text(out.file("config.json"), c.used().dump(2) + "\n");
  out.commit();
  if (!unstable.empty()) throw RuntimeError("a trial stopped: " + unstable + " (results in " + dir + ")");
}

}  // namespace sa
