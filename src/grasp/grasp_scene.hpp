#pragma once
// What the grasping experiment needs to know about scenes/grasp.xml, looked up once by name:
// the objects obj_<colour>_<n> (their free joints, shapes and grasp orientations), the table top,
// the static obstacles, the bin and which geoms belong to the robot (arm links, gripper, pads).
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "robot/arm.hpp"

namespace sa {

struct GraspObject {
  std::string name, colour;  // "obj_red_1", "red"
  int body = -1;
  int main_geom = -1;  // the geom named like the body (box or cylinder)
  int qpos_adr = -1, dof_adr = -1;
  bool cylinder = false;
  Vec3 half = Vec3::Zero();  // half extents of the main geom (cylinder: r, r, h/2)
};

struct GraspScene {
  const mjModel* m = nullptr;
  std::vector<GraspObject> objects;  // in body order
  int table_geom = -1;
  std::vector<int> obstacle_geoms;  // obstacle_<n>
  std::vector<int> bin_geoms;       // children of body "bin"
  std::vector<int> world_geoms;     // other static geoms the robot may hit (legs, stand, pedestal)
  int bin_body = -1;
  Vec3 bin_lo = Vec3::Zero(), bin_hi = Vec3::Zero();  // inside of the bin (world), above its floor
  int tcp_site = -1;
  int gripper_act = -1;
  double grip_open = -0.4, grip_closed = 0.9;  // actuator ctrlrange
  int gripper_base = -1;                       // body; the gripper is its subtree
  std::vector<char> robot_geom;                // per geom: 1 arm link, 2 gripper (palm, fingers, pads)
  std::vector<char> pad_geom;                  // per geom: 1 finger A pad/tip, 2 finger B or C pad/tip
  double table_z = 0.7;                        // table top height
};

// Reads the scene. Throws InputError naming what is missing.
GraspScene grasp_scene_make(const mjModel* m);

// The direction camera `name` looks along (world): what the operator's screen shows in depth.
// InputError naming the scene when it has no such camera.
Vec3 camera_axis(const mjModel* m, const std::string& name);

// A solid as a route over the table sees it: a vertical column of radius r about c, up to top.
struct RouteSolid {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  double r = 0, top = 0;
};
// The static solids a route must pass over (the obstacles and the bin's walls and floor), placed
// from d (after its kinematics).
std::vector<RouteSolid> route_solids(const GraspScene& s, const mjData* d);
// The gripper's reach to the side of the tcp at d (its geoms' bounding spheres), m.
double gripper_side_reach(const GraspScene& s, const mjData* d);
// How far the fingertips reach below the tcp at d, m.
double fingertip_depth(const GraspScene& s, const mjData* d);
// The top of the tallest solid whose column comes within `widen` of the segment a-b (x-y), or
// -INFINITY when none does.
double route_top(const std::vector<RouteSolid>& solids, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                 double widen);

// Object pose from the simulation state.
Vec3 object_pos(const GraspScene& s, const mjData* d, int k);
Mat3 object_rot(const GraspScene& s, const mjData* d, int k);
double object_speed(const GraspScene& s, const mjData* d, int k);

// Index of the object whose geom is g, or -1.
int object_of_geom(const GraspScene& s, int g);

// Grasp orientation g_t for object k (paper eq. 8): gripper approach axis straight down, the
// fingers' closing direction (gripper x) across the narrower horizontal side of a box, the yaw
// chosen among the symmetric ones within 3/4 pi of yaw_home as the one nearest to yaw_now (the
// least rotation); a cylinder keeps yaw_now.
Mat3 grasp_rotation(const GraspObject& o, const Mat3& R_obj, double yaw_now, double yaw_home);
// How far the fingers' closing direction (gripper x, at yaw_gripper) is turned from the narrow
// side of object k, modulo the object's symmetry: 0 for a cylinder, at most pi/4 for a square box
// and pi/2 for a rectangle.
double grasp_misalignment(const GraspObject& o, const Mat3& R_obj, double yaw_gripper);
// R_goal, or the rotation max_angle from R_now towards it (about the same axis) when it is
// farther: the orientation goal of one cycle.
Mat3 rotation_step(const Mat3& R_now, const Mat3& R_goal, double max_angle);
// Gripper pointing down with yaw about world z (the tcp frame of the home keyframe at yaw 0).
Mat3 gripper_down(double yaw);
double gripper_yaw(const Mat3& R_tcp);

// The object rests inside the bin: centre within the bin's inner walls, above its floor and at most
// the object's smallest half extent above the rim (on top of a pile), slower than v_rest.
bool object_in_bin(const GraspScene& s, const mjData* d, int k, double v_rest);

// Colour order: the objects' indices sorted by the position of their colour in `order`, then
// by name; objects whose colour is not listed are left out. Throws InputError for a colour
// that no object has.
std::vector<int> object_order(const GraspScene& s, const std::vector<std::string>& order);

}  // namespace sa
