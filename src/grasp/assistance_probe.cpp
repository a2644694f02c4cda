#include "grasp/assistance_probe.hpp"

#include <algorithm>
#include <cmath>

#include "grasp/grasp_experiment.hpp"

namespace sa {

namespace {

constexpr double kSpeed = 0.25;  // m/s, the gamepad's full deflection
constexpr double kGain = 3.0;    // 1/s, the scripted operator's closed loop

Vec3 go(const Vec3& from, const Vec3& goal) {
  Vec3 v = kGain * (goal - from);
  if (v.norm() > kSpeed) v *= kSpeed / v.norm();
  return v;
}

// Through waypoints (each reached within 5 mm), then a final leg of its own.
class Waypoints {
 public:
  void add(const Vec3& p) { pts_.push_back(p); }
  // True while there are waypoints left; v is the command towards the current one.
  bool step(const Vec3& tcp, Vec3& v) {
    while (i_ < pts_.size() && (pts_[i_] - tcp).norm() < 0.005) ++i_;
    if (i_ >= pts_.size()) return false;
    v = go(tcp, pts_[i_]);
    return true;
  }

 private:
  std::vector<Vec3> pts_;
  std::size_t i_ = 0;
};

class MarginProbe final : public CommandSource {
 public:
  MarginProbe(const Vec3& start, const Vec3& axis_point, double safe_z) : axis_(axis_point) {
    route_.add(Vec3(start.x(), start.y(), safe_z));
    route_.add(start);
  }
  const char* name() const override { return "margin_probe"; }
  bool next(const OperatorView& view, GripCommand& c) override {
    c.grip = false;
    if (t0_ < 0 && route_.step(view.tcp, c.v)) return view.t < 20;
    if (t0_ < 0) t0_ = view.t;
    Vec3 d = axis_ - view.tcp;
    d.z() = 0;
    c.v = kSpeed * d.normalized();
    pushing = view.t - t0_;
    return pushing < 1.5;
  }
  double pushing = -1;  // s since the push began

 private:
  Waypoints route_;
  Vec3 axis_;
  double t0_ = -1;
};

class CaptureProbe final : public CommandSource {
 public:
  CaptureProbe(const Vec3& above, double safe_z, std::vector<Vec3> aims) : aims_(std::move(aims)) {
    route_.add(Vec3(above.x(), above.y(), safe_z));
    route_.add(above);
  }
  const char* name() const override { return "capture_probe"; }
  bool next(const OperatorView& view, GripCommand& c) override {
    c.grip = false;
    if (t0_ < 0 && route_.step(view.tcp, c.v)) return view.t < 20;
    if (t0_ < 0) t0_ = view.t;
    const double s = view.t - t0_;
    aim = static_cast<int>(s / 1.2);
    if (aim >= static_cast<int>(aims_.size())) return false;
    c.v = go(view.tcp, aims_[static_cast<std::size_t>(aim)]);
    ending = s - aim * 1.2 > 1.2 - 0.02 - 1e-9;  // the last cycle of this aim
    return true;
  }
  int aim = -1;
  bool ending = false;

 private:
  Waypoints route_;
  std::vector<Vec3> aims_;
  double t0_ = -1;
};

double top_of(const Shape& s) { return s.c.z() + (s.R.cwiseAbs() * s.half).z(); }

}  // namespace

AssistanceProbe assistance_probe(const GraspSetup& g, const Settings& s) {
  AssistanceProbe out;
  const GraspScene& sc = g.scene;
  // The scene at rest, for where things are.
  DataPtr d = data_make(g.m.get());
  scene_reset(g.m.get(), d.get(), "home");
  ClearanceOptions co = g.p.env.clearance;
  co.patch_radius = g.p.env.map.patch_radius;
  ClearanceModel placed(sc, g.arm, co);
  placed.update(d.get());
  double highest = sc.table_z;
  for (const Shape& sh : placed.shapes()) highest = std::max(highest, top_of(sh));
  const double safe_z = highest + 0.25;  // the tcp here keeps the fingers well above everything

  // Margin: the tallest obstacle, approached from the side that faces the robot's base.
  int obst = -1;  // shapes 1 .. obstacles: the obstacles (ClearanceModel's order)
  for (int j = 1; j <= static_cast<int>(sc.obstacle_geoms.size()); ++j)
    if (obst < 0 ||
        top_of(placed.shapes()[static_cast<std::size_t>(j)]) > top_of(placed.shapes()[static_cast<std::size_t>(obst)]))
      obst = j;
  if (obst >= 0) {
    const Shape& o = placed.shapes()[static_cast<std::size_t>(obst)];
    const Vec3 base = Eigen::Map<const Vec3>(d->xpos + 3 * g.arm.base_body);
    Vec3 dir = base - o.c;
    dir.z() = 0;
    dir.normalize();
    const double extent = (o.R.cwiseAbs() * o.half).head<2>().cwiseProduct(dir.head<2>().cwiseAbs()).sum();
    const Vec3 start = Vec3(o.c.x(), o.c.y(), top_of(o) - 0.03) + (extent + 0.12) * dir;
    auto own = std::make_unique<MarginProbe>(start, o.c, safe_z);
    MarginProbe& probe = *own;
    GraspTrial t(g, s, std::move(own));
    t.limits.grace = 0;
    t.limits.time_limit = 30;
    double sum = 0;
    int n = 0;
    const TrialResult r = t.run(0, 0, [&](const Cycle&) {
      if (probe.pushing < 1.0) return;
      const ClearanceReading cr = t.env.clearance(-1);
      sum += std::max(0.0, cr.min[kObstacle]);
      ++n;
    });
    out.sim_s += r.sim_time;
    out.measure.margin = n ? sum / n : 0;
  }

  // Capture: the first object of the order, aimed beside, away from its nearest neighbour.
  if (!g.order.empty()) {
    const int k = g.order[0];
    const Vec3 obj = object_pos(sc, d.get(), k);
    Vec3 away(1, 0, 0);
    double nearest = 1e9;
    for (std::size_t j = 0; j < placed.shapes().size(); ++j) {
      const int cls = placed.shape_class(static_cast<int>(j));
      if (cls == kTable || placed.shape_object(static_cast<int>(j)) == k) continue;
      Vec3 n;
      const double dist = shape_distance(placed.shapes()[j], obj, n);
      if (dist < nearest && n.head<2>().norm() > 1e-6) {
        nearest = dist;
        away = Vec3(n.x(), n.y(), 0).normalized();
      }
    }
    const double h = g.p.op.approach_height;
    std::vector<Vec3> aims;
    for (double r : {0.04, 0.025, 0.01}) {
      out.offsets.push_back(r);
      aims.push_back(obj + r * away + Vec3(0, 0, h));
    }
    auto own = std::make_unique<CaptureProbe>(aims.front(), safe_z, aims);
    CaptureProbe& probe = *own;
    GraspTrial t(g, s, std::move(own));
    t.limits.grace = 0;
    t.limits.time_limit = 40;
    out.errors.assign(out.offsets.size(), 0.0);
    const TrialResult r = t.run(0, 0, [&](const Cycle&) {
      if (!probe.ending || probe.aim < 0) return;
      const Vec3 tcp = Eigen::Map<const Vec3>(t.env.data()->site_xpos + 3 * sc.tcp_site);
      out.errors[static_cast<std::size_t>(probe.aim)] = (tcp - object_pos(sc, t.env.data(), k)).head<2>().norm();
    });
    out.sim_s += r.sim_time;
    for (std::size_t i = 0; i < out.offsets.size(); ++i)
      out.measure.capture = std::max(out.measure.capture, out.offsets[i] - out.errors[i]);
  }
  return out;
}

}  // namespace sa
