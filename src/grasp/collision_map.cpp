#include "grasp/collision_map.hpp"

#include <cmath>

#include <Eigen/Geometry>

#include "util/error.hpp"

namespace sa {

namespace {

int samples(double length, double spacing) { return std::max(2, static_cast<int>(std::ceil(length / spacing)) + 1); }

// Samples a rectangle centred at c spanned by the half axes a and b.
void sample_face(const Vec3& c, const Vec3& a, const Vec3& b, double spacing, std::vector<Vec3>& out) {
  const int na = samples(2 * a.norm(), spacing), nb = samples(2 * b.norm(), spacing);
  for (int i = 0; i < na; ++i)
    for (int j = 0; j < nb; ++j) {
      const double u = -1 + 2.0 * i / (na - 1), v = -1 + 2.0 * j / (nb - 1);
      out.push_back(c + u * a + v * b);
    }
}

// Surface samples of a box (all faces, or the top only) or a cylinder, in the geom frame.
std::vector<Vec3> sample_geom(const mjModel* m, int g, double spacing, bool top_only) {
  std::vector<Vec3> pts;
  const double* sz = m->geom_size + 3 * g;
  if (m->geom_type[g] == mjGEOM_BOX) {
    const Vec3 h(sz[0], sz[1], sz[2]);
    const Vec3 X(h.x(), 0, 0), Y(0, h.y(), 0), Z(0, 0, h.z());
    sample_face(Z, X, Y, spacing, pts);
    if (!top_only) {
      sample_face(-Z, X, Y, spacing, pts);
      sample_face(X, Y, Z, spacing, pts);
      sample_face(-X, Y, Z, spacing, pts);
      sample_face(Y, X, Z, spacing, pts);
      sample_face(-Y, X, Z, spacing, pts);
    }
  } else if (m->geom_type[g] == mjGEOM_CYLINDER) {
    const double r = sz[0], hz = sz[1];
    const int nc = samples(2 * M_PI * r, spacing), nz = samples(2 * hz, spacing);
    for (int i = 0; i < nc - 1; ++i) {
      const double a = 2 * M_PI * i / (nc - 1);
      for (int j = 0; j < nz; ++j) pts.emplace_back(r * std::cos(a), r * std::sin(a), -hz + 2 * hz * j / (nz - 1));
    }
    for (const double z : {hz, -hz})
      for (double rr = r - spacing; rr > 0; rr -= spacing) {
        const int n = samples(2 * M_PI * rr, spacing);
        for (int i = 0; i < n - 1; ++i) {
          const double a = 2 * M_PI * i / (n - 1);
          pts.emplace_back(rr * std::cos(a), rr * std::sin(a), z);
        }
      }
  } else {
    throw InputError(std::string("collision map: geom '") +
                     (mj_id2name(m, mjOBJ_GEOM, g) ? mj_id2name(m, mjOBJ_GEOM, g) : "?") +
                     "' is neither a box nor a cylinder");
  }
  return pts;
}

}  // namespace

CollisionMap::CollisionMap(const GraspScene& s, const CollisionMapOptions& o) : s_(s), o_(o) {
  const auto add = [&](int g, int owner, bool top_only) {
    for (const Vec3& p : sample_geom(s.m, g, o.spacing, top_only)) {
      local_.push_back(p);
      geom_.push_back(g);
      owner_.push_back(owner);
    }
  };
  add(s.table_geom, -1, true);
  for (int g : s.obstacle_geoms) add(g, -1, false);
  if (o.bin)
    for (int g : s.bin_geoms) add(g, -1, false);
  for (std::size_t k = 0; k < s.objects.size(); ++k) add(s.objects[k].main_geom, static_cast<int>(k), false);
  world_.resize(local_.size());
  obj_pos_.assign(s.objects.size(), Vec3::Zero());
  built_obj_pos_.assign(s.objects.size(), Vec3::Constant(1e9));
}

void CollisionMap::update(const mjData* d) {
  for (std::size_t i = 0; i < local_.size(); ++i) {
    const int g = geom_[i];
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(d->geom_xmat + 9 * g);
    world_[i] = Eigen::Map<const Vec3>(d->geom_xpos + 3 * g) + R * local_[i];
  }
  for (std::size_t k = 0; k < obj_pos_.size(); ++k) obj_pos_[k] = object_pos(s_, d, static_cast<int>(k));
}

Vec3 CollisionMap::patch_centre(int excluded) const {
  // Only an object resting low (on the table, or on the floor or a pile in the bin) needs what
  // it rests on cleared; one carried high must not clear what it is carried over.
  if (excluded < 0 || obj_pos_[excluded].z() > s_.table_z + 0.1) return Vec3::Constant(1e9);
  return obj_pos_[excluded];
}

bool CollisionMap::is_excluded(int i, int excluded, const Vec3& patch) const {
  if (excluded >= 0 && owner_[i] == excluded) return true;
  // The support column: whatever lies under the object within patch_radius (table top, bin
  // floor, the objects it is piled on) is where the fingers must go to close around it.
  const Vec3& p = world_[i];
  return p.z() < patch.z() && (p - patch).head<2>().squaredNorm() < o_.patch_radius * o_.patch_radius;
}

bool CollisionMap::fill(History& h, int excluded) {
  const Vec3 patch = patch_centre(excluded);
  bool changed = excluded != built_excluded_ || (patch - built_patch_).norm() > o_.moved;
  for (std::size_t k = 0; k < obj_pos_.size() && !changed; ++k)
    if (static_cast<int>(k) != excluded && (obj_pos_[k] - built_obj_pos_[k]).norm() > o_.moved) changed = true;
  if (!changed) return false;
  h.clear();
  for (std::size_t i = 0; i < world_.size(); ++i)
    if (!is_excluded(static_cast<int>(i), excluded, patch)) h.add(world_[i]);
  built_excluded_ = excluded;
  built_patch_ = patch;
  built_obj_pos_ = obj_pos_;
  return true;
}

double CollisionMap::clearance(const Vec3& p, int excluded, double far) const {
  const Vec3 patch = patch_centre(excluded);
  double best2 = far * far;
  for (std::size_t i = 0; i < world_.size(); ++i) {
    const double d2 = (world_[i] - p).squaredNorm();
    if (d2 < best2 && !is_excluded(static_cast<int>(i), excluded, patch)) best2 = d2;
  }
  return std::sqrt(best2);
}

}  // namespace sa
