// The whole arm's clearance geometry (core/shape.hpp, core/sphere_model.hpp,
// grasp/clearance_model.hpp): exact distances to boxes and cylinders, the sphere cover holding
// every robot geom, point Jacobians from the shared evaluation, and the per-cycle pairs.
#include <cstdio>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "fixtures.hpp"
#include "grasp/clearance_model.hpp"
#include "grasp/grasp_experiment.hpp"
#include "harness/experiments.hpp"

namespace sa {
namespace {

// Brute-force signed distance: the nearest of many surface samples (outside), sign from inside-ness.
double sampled_distance(const Shape& s, const Vec3& p) {
  const Vec3 q = s.R.transpose() * (p - s.c);
  double best = 1e9;
  const int n = 120;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      const double u = -1 + 2.0 * i / n, v = -1 + 2.0 * j / n;
      if (s.kind == Shape::Kind::Box) {
        for (int f = 0; f < 6; ++f) {
          Vec3 x;
          const int a = f / 2;
          x[a] = (f % 2 ? 1 : -1) * s.half[a];
          x[(a + 1) % 3] = u * s.half[(a + 1) % 3];
          x[(a + 2) % 3] = v * s.half[(a + 2) % 3];
          best = std::min(best, (x - q).norm());
        }
      } else {
        const double ang = M_PI * u, r = s.half.x(), h = s.half.z();
        best = std::min(best, (Vec3(r * std::cos(ang), r * std::sin(ang), v * h) - q).norm());  // side
        const double rr = 0.5 * (v + 1) * r;
        for (double z : {-h, h}) best = std::min(best, (Vec3(rr * std::cos(ang), rr * std::sin(ang), z) - q).norm());
      }
    }
  const bool inside = s.kind == Shape::Kind::Box
                          ? (q.cwiseAbs().array() <= s.half.array()).all()
                          : std::hypot(q.x(), q.y()) <= s.half.x() && std::abs(q.z()) <= s.half.z();
  return inside ? -best : best;
}

TEST(Shape, DistanceIsExactAndItsGradientTheDirectionFromTheSurface) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.12, 0.12);
  for (const Shape::Kind kind : {Shape::Kind::Box, Shape::Kind::Cylinder}) {
    Shape s;
    s.kind = kind;
    s.c = Vec3(0.5, -0.1, 0.8);
    s.R = Eigen::AngleAxisd(0.7, Vec3(0.3, -0.2, 1).normalized()).toRotationMatrix();
    s.half = kind == Shape::Kind::Box ? Vec3(0.05, 0.02, 0.08) : Vec3(0.03, 0.03, 0.06);
    for (int t = 0; t < 60; ++t) {
      const Vec3 p = s.c + Vec3(u(rng), u(rng), u(rng));
      Vec3 n;
      const double d = shape_distance(s, p, n);
      // Against the sampled surface: within the sampling's resolution (1.7 mm on the largest face).
      EXPECT_NEAR(d, sampled_distance(s, p), 2e-3) << "point " << t;
      EXPECT_NEAR(n.norm(), 1.0, 1e-12);
      // The gradient by central differences (away from the medial surfaces, where it is one-sided).
      Vec3 g;
      const double h = 1e-6;
      Vec3 scratch;
      for (int i = 0; i < 3; ++i) {
        Vec3 a = p, b = p;
        a[i] += h;
        b[i] -= h;
        g[i] = (shape_distance(s, a, scratch) - shape_distance(s, b, scratch)) / (2 * h);
      }
      if (d > 0) {
        EXPECT_LT((g - n).norm(), 1e-5) << "point " << t;
      }
    }
  }
}

// Every robot geom of the grasp scene that the model covers lies inside the union of its spheres
// (sampled), and no sphere reaches farther past its geom than the protrusion reported.
TEST(SphereModel, CoverHoldsEveryGeomWithinItsProtrusion) {
  ModelPtr m = scene_load("grasp");
  DataPtr d = data_make(m.get());
  mj_forward(m.get(), d.get());
  std::mt19937 rng(5);
  int covered = 0;
  double worst = 0;
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_type[g] != mjGEOM_BOX && m->geom_type[g] != mjGEOM_CYLINDER && m->geom_type[g] != mjGEOM_CAPSULE)
      continue;
    const char* name = mj_id2name(m.get(), mjOBJ_GEOM, g);
    if (!name || (std::string(name).rfind("lwr_", 0) != 0 && std::string(name).rfind("gripper_", 0) != 0)) continue;
    std::vector<BodySphere> cover;
    const double past = sphere_cover(m.get(), g, 0.012, cover);
    worst = std::max(worst, past);
    ++covered;
    // Sample the geom's surface (its own frame) and check that a sphere holds each point: then a
    // point outside is at least as near the cover as the geom.
    const double* sz = m->geom_size + 3 * g;
    const Vec3 pos = Eigen::Map<const Vec3>(m->geom_pos + 3 * g);
    const Eigen::Quaterniond q(m->geom_quat[4 * g], m->geom_quat[4 * g + 1], m->geom_quat[4 * g + 2],
                               m->geom_quat[4 * g + 3]);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int t = 0; t < 600; ++t) {
      Vec3 x(u(rng), u(rng), u(rng));
      const int axis = t % 3;
      if (m->geom_type[g] == mjGEOM_BOX) {
        x[axis] = x[axis] < 0 ? -1 : 1;  // onto a face
        x = x.cwiseProduct(Vec3(sz[0], sz[1], sz[2]));
      } else if (m->geom_type[g] == mjGEOM_CYLINDER) {
        const double a = M_PI * x.x();
        const double rr = axis == 0 ? sz[0] : sz[0] * std::sqrt(0.5 * (x.y() + 1));
        x = Vec3(rr * std::cos(a), rr * std::sin(a), axis == 0 ? x.z() * sz[1] : (axis == 1 ? sz[1] : -sz[1]));
      } else {
        x = x.normalized() * sz[0];  // a point of the capsule's surface: the sphere swept along its axis
        x.z() += u(rng) * sz[1];
      }
      const Vec3 b = pos + q.normalized().toRotationMatrix() * x;  // body frame
      bool held = false;
      for (const BodySphere& s : cover) held = held || (s.local - b).norm() <= s.r + 1e-12;
      ASSERT_TRUE(held) << name << " point " << x.transpose();
    }
    std::printf("[ %-22s ] %3zu spheres, reach past it %.1f mm\n", name, cover.size(), 1e3 * past);
  }
  EXPECT_GT(covered, 20);
  EXPECT_LT(worst, 0.05);
}

// A scripted operator: through waypoints at the gamepad's full speed (closed loop, 3/s), each
// held for its own time once reached within 5 mm (or after 4 s, when something is in the way).
class Script final : public CommandSource {
 public:
  struct Leg {
    Vec3 goal;
    bool grip;
    double hold;  // s once reached
  };
  explicit Script(std::vector<Leg> legs) : legs_(std::move(legs)) {}
  const char* name() const override { return "script"; }
  bool next(const OperatorView& view, GripCommand& c) override {
    if (i_ >= legs_.size()) return false;
    const Leg& l = legs_[i_];
    if (t0_ < 0) t0_ = view.t;
    if (reached_ < 0 && ((l.goal - view.tcp).norm() < 0.005 || view.t - t0_ > 4)) reached_ = view.t;
    c.v = 3.0 * (l.goal - view.tcp);
    if (c.v.norm() > 0.25) c.v *= 0.25 / c.v.norm();
    c.grip = l.grip;
    if (reached_ >= 0 && view.t - reached_ >= l.hold) {
      ++i_;
      t0_ = reached_ = -1;
    }
    return true;
  }

 private:
  std::vector<Leg> legs_;
  std::size_t i_ = 0;
  double t0_ = -1, reached_ = -1;
};

double top_of(const Shape& s) { return s.c.z() + (s.R.cwiseAbs() * s.half).z(); }

// Contacts made on purpose, in direct control, each classified: the tool pushed sideways into the
// tallest obstacle (obstacles), the open gripper pressed onto the bare table in front of it
// (table), then the target grasped where it lies, the fingertips closing down to the table around
// it (counted apart, not a collision). Without the protective stop, which would hold the script
// off the table before it pressed in (the stop has its own test in test_operator.cpp).
TEST(ContactClasses, ScriptedContactsAreCountedPerClass) {
  Config c;
  for (const char* set :
       {"mode=\"direct\"", "task.objects=1", "render.enabled=false", "task.protective_stop.duration=0"})
    c.set(set);
  Settings s = experiment_settings("grasp", c);
  const auto g = grasp_setup(s, false);
  DataPtr d = data_make(g->m.get());
  scene_reset(g->m.get(), d.get(), "home");
  ClearanceModel cm(g->scene, g->arm, g->p.env.clearance);
  cm.update(d.get());
  int obst = -1;
  for (std::size_t j = 0; j < cm.shapes().size(); ++j)
    if (cm.shape_class(static_cast<int>(j)) == kObstacle && cm.shape_object(static_cast<int>(j)) < 0 &&
        (obst < 0 || top_of(cm.shapes()[j]) > top_of(cm.shapes()[static_cast<std::size_t>(obst)])))
      obst = static_cast<int>(j);
  ASSERT_GE(obst, 0);
  const Shape& o = cm.shapes()[static_cast<std::size_t>(obst)];
  const Vec3 base = Eigen::Map<const Vec3>(d->xpos + 3 * g->arm.base_body);
  Vec3 dir = base - o.c;
  dir.z() = 0;
  dir.normalize();
  const double extent = (o.R.cwiseAbs() * o.half).head<2>().cwiseProduct(dir.head<2>().cwiseAbs()).sum();
  const double safe_z = top_of(o) + 0.25, table = g->scene.table_z;
  const Vec3 start = Vec3(o.c.x(), o.c.y(), top_of(o) - 0.03) + (extent + 0.12) * dir;
  const Vec3 obj = object_pos(g->scene, d.get(), g->order[0]);
  const std::vector<Script::Leg> legs{
      {Vec3(start.x(), start.y(), safe_z), false, 0},
      {start, false, 0},
      {Vec3(o.c.x(), o.c.y(), start.z()), false, 0.5},  // into the obstacle
      {start, false, 0},
      {Vec3(start.x(), start.y(), table - 0.02), false, 0.5},  // the gripper pressed onto the table
      {Vec3(start.x(), start.y(), safe_z), false, 0},
      {Vec3(obj.x(), obj.y(), safe_z), false, 0},
      {obj + Vec3(0, 0, g->p.op.approach_height), false, 0},
      {obj - Vec3(0, 0, 0.015), false, 0.3},
      {obj - Vec3(0, 0, 0.015), true, 1.0}};  // closing low around the target
  GraspTrial t(*g, s, std::make_unique<Script>(legs));
  t.limits.time_limit = 40;
  t.limits.grace = 0;
  const TrialResult res = t.run(1, 1);
  std::printf("%s at %.2f s\n", res.stop_reason.c_str(), res.sim_time);
  const GraspTally& r = t.env.tally();
  std::printf(
      "onsets obstacles %d bin %d objects %d table %d; cycles %d %d %d %d; target table %d onsets %d cycles; "
      "min clearance %.4f %.4f %.4f %.4f\n",
      r.onsets[kObstacle], r.onsets[kBin], r.onsets[kObject], r.onsets[kTable], r.cycles[kObstacle], r.cycles[kBin],
      r.cycles[kObject], r.cycles[kTable], r.target_table_onsets, r.target_table_cycles, r.min_clearance[kObstacle],
      r.min_clearance[kBin], r.min_clearance[kObject], r.min_clearance[kTable]);
  EXPECT_GE(r.onsets[kObstacle], 1);
  EXPECT_GE(r.cycles[kObstacle], 10);  // held against it for 4.5 s
  EXPECT_LE(r.min_clearance[kObstacle], 0.0);
  EXPECT_GE(r.onsets[kTable], 1);
  EXPECT_LE(r.min_clearance[kTable], 0.0);
  EXPECT_EQ(r.onsets[kBin], 0);
  EXPECT_GT(r.min_clearance[kBin], 0.05);
  EXPECT_GE(r.target_table_cycles, 1);
  EXPECT_EQ(r.collisions(), r.onsets[kObstacle] + r.onsets[kBin] + r.onsets[kObject] + r.onsets[kTable]);
}

}  // namespace
}  // namespace sa
