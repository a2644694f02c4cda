// BM_Term/<term>: one term's value and Jacobian from an already evaluated EffFrame, the work each
// term adds per iterate on top of the shared kinematics (BM_KinematicsJacobian). Goals are those
// of a spraying cycle at the home posture (SprayTask::set_goal); EffPos and EffOri, the grasping
// terms, get a goal 5 cm and 0.3 rad away; AvoidLookAtSphere has 469 points (one job's history).
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "bench_scene.hpp"
#include "core/terms/eff_ori.hpp"
#include "core/terms/eff_pos.hpp"
#include "spray/spray_task.hpp"

namespace sa {
namespace {

struct TermBench {
  BenchScene& s = bench_scene();
  EffPos eff_pos;
  EffOri eff_ori;
  LookAt look_at;
  EffAxisAlign axis_align;
  StandoffDist standoff;
  Nominal nominal;
  MotionSmooth smooth;
  GazeAt gaze_at;
  AvoidLookAtSphere avoid;
  std::vector<Vec3> points;
  EffFrame f;

  TermBench() {
    ArmKin k = arm_kin_make(s.arm);
    eff_frame_eval(s.arm, k, s.nozzle, s.home, f);
    standoff.delta = spray_standoff(s.m.get());
    const Vec3 p_t = f.o + standoff.delta * f.axis() + 0.04 * f.R.col(0);
    look_at.p = standoff.p = gaze_at.p = p_t;
    axis_align.d = f.axis();
    nominal.x_n = s.home;
    smooth.reset(s.home);
    for (int i = 0; i < 469; ++i)  // a 7-row raster over the wall around p_t
      points.push_back(p_t + 0.01 * ((i % 67) - 33) * f.R.col(0) + 0.07 * ((i / 67) - 3) * f.R.col(1));
    avoid.points = points;
    eff_pos.y = f.o + Vec3(0.05, 0, 0);
    eff_ori.g = Eigen::AngleAxisd(0.3, Vec3::UnitZ()).toRotationMatrix() * f.R;
  }
  const Term& term(int i) const {
    const Term* all[] = {&eff_pos, &eff_ori, &look_at, &axis_align, &standoff, &nominal, &smooth, &gaze_at, &avoid};
    return *all[i];
  }
};

constexpr int kTerms = 9;

void BM_Term(benchmark::State& state) {
  static TermBench b;  // the scene and goals once per process
  const Term& t = b.term(static_cast<int>(state.range(0)));
  VecX phi(t.dim());
  TermJac J(t.dim(), kArmDof);
  for (auto _ : state) {
    t.eval(b.f, phi, J);
    benchmark::DoNotOptimize(J.data());
  }
  state.SetLabel(t.name());
}
BENCHMARK(BM_Term)->DenseRange(0, kTerms - 1);

}  // namespace
}  // namespace sa

// BM_GraspClearanceCycle/<rho>: one grasping control cycle, setup + solve with SLSQP, in input
// modulation with the whole arm's clearance cost on (rho = task.rho.clearance) or off (0), the
// gripper driven at the gamepad's full speed (0.25 m/s) at the tallest obstacle and back, the
// probe's path (grasp/assistance_probe.hpp): about 12 pairs a cycle, a bound reached in under a tenth
// of the cycles (counters pairs, acting). The cycles are
// kinematic (x_t = the command, no physics), so only the control cycle is timed. Counters as
// BM_Cycle's; the term's cost a cycle is the difference of kin_evals between rho > 0 and 0.
#include "grasp/grasp_experiment.hpp"
#include "harness/experiments.hpp"

namespace sa {
namespace {

class GraspCycleLoop {
 public:
  explicit GraspCycleLoop(double rho) {
    Config c;
    for (const std::string& set : {std::string("mode=\"modulation\""), std::string("solver.backend=\"slsqp\""),
                                   std::string("render.enabled=false"), "task.rho.clearance=" + std::to_string(rho)})
      c.set(set);
    for (const auto& s : bench_sets()) c.set(s);
    s_ = std::make_unique<Settings>(experiment_settings("grasp", c));
    g_ = grasp_setup(*s_, false);
    env_ = std::make_unique<GraspEnv>(g_->m.get(), g_->arm, g_->scene, g_->order, g_->p.env, g_->p.common.dt);
    task_ = std::make_unique<GraspTask>(*env_, g_->p.task);
    arbiter_ = arbiter_make("modulation", *s_);
    arbiter_->attach(task_->problem(), task_->history_constraint());
    solver_ = solver_make(g_->p.common.solver);
    k_ = arm_kin_make(g_->arm);
    x_t_ = arm_home(g_->m.get(), g_->arm);
    task_->reset(x_t_);
    // The tallest obstacle; the path: 12 cm in front of it (towards the base), 3 cm below its top.
    const ClearanceModel& cm = env_->clearance_model();
    int obst = 1;
    for (int j = 1; j <= static_cast<int>(g_->scene.obstacle_geoms.size()); ++j)
      if (cm.shapes()[static_cast<std::size_t>(j)].c.z() + cm.shapes()[static_cast<std::size_t>(j)].half.z() >
          cm.shapes()[static_cast<std::size_t>(obst)].c.z() + cm.shapes()[static_cast<std::size_t>(obst)].half.z())
        obst = j;
    const Shape& o = cm.shapes()[static_cast<std::size_t>(obst)];
    dir_ = Vec3(-o.c.x(), -o.c.y(), 0).normalized();
    axis_ = o.c;
    start_ = Vec3(o.c.x(), o.c.y(), o.c.z() + o.half.z() - 0.03) + (0.02 + 0.12) * dir_;
    for (int i = 0; i < 400; ++i) step(true);  // to the start, untimed
    cycles = 0;
    cpu_s = 0;
  }

  const CycleReport& step(bool to_start = false) {
    Cycle c;
    c.t = 0.02 * k_cycle_++;
    c.x_t = x_t_;
    EffFrame f;
    eff_frame_eval(g_->arm, k_, g_->scene.tcp_site, x_t_, f);
    c.phi = f.o;
    c.R_phi = f.R;
    Vec3 v;
    if (to_start) {
      v = 3 * (start_ - f.o);
    } else {  // at the obstacle for 1 s, back for 1 s
      v = (k_cycle_ / 50) % 2 ? Vec3(dir_) : Vec3(-dir_);
      v.z() = 3 * (start_.z() - f.o.z());
    }
    if (v.norm() > 0.25) v *= 0.25 / v.norm();
    c.in.h = f.o + 0.02 * v;
    c.in.R_h = env_->R_home();
    c.cmd = cycle_run(
        task_->problem(), x_t_, 0.02,
        [&] {
          task_->observe(c);
          if (const unsigned need = arbiter_->policy_need()) task_->policy(c, need, c.a);
          ArbiterIn in;
          in.phi = c.phi;
          in.h = c.in.h;
          in.R_h = c.in.R_h;
          in.e = &task_->history();
          in.a = c.a;
          arbiter_->control(in, c.out);
          task_->set_goal(c);
          return true;
        },
        [&](Problem& p, Vec7& x) { return arbiter_->solve(p, *solver_, x); }, r_);
    task_->sent(c.cmd.x);
    x_t_ = c.cmd.x;
    ++cycles;
    cpu_s += r_.setup_cpu_s + r_.solve_cpu_s;
    iterations += r_.solve.iterations;
    pairs += task_->clearance_pairs();
    acting += task_->clearance_acting();
    return r_;
  }

  int cycles = 0;
  double cpu_s = 0, iterations = 0, pairs = 0, acting = 0;

 private:
  std::unique_ptr<Settings> s_;
  std::unique_ptr<GraspSetup> g_;
  std::unique_ptr<GraspEnv> env_;
  std::unique_ptr<GraspTask> task_;
  std::unique_ptr<Arbiter> arbiter_;
  std::unique_ptr<Solver> solver_;
  ArmKin k_;
  Vec7 x_t_;
  Vec3 dir_, axis_, start_;
  int k_cycle_ = 0;
  CycleReport r_;
};

void BM_GraspClearanceCycle(benchmark::State& state) {
  const double kin = kinematics_jacobian_s();
  GraspCycleLoop loop(static_cast<double>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(loop.step().solve.cost);
  const double n = loop.cycles;
  state.counters["cycle_us"] = 1e6 * loop.cpu_s / n;
  state.counters["kin_evals"] = loop.cpu_s / n / kin;
  state.counters["iterations"] = loop.iterations / n;
  state.counters["pairs"] = loop.pairs / n;
  state.counters["acting"] = loop.acting / n;
}
BENCHMARK(BM_GraspClearanceCycle)->Arg(0)->Arg(1000)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace sa
