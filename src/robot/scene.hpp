#pragma once
// Loading a compiled MuJoCo scene, with errors that name the file. The model is immutable once
// loaded; each user (simulation, kinematics workspace, renderer) owns its own mjData.
#include <memory>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

namespace sa {

// Deletes the model and forgets its file name (scene_name).
void scene_delete(mjModel* m);
struct ModelDeleter {
  void operator()(mjModel* m) const { scene_delete(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// Resolves a scene name: a path that exists is used as is; otherwise "NAME" or "NAME.xml" is looked
// up in the project's scenes/ directory. Throws InputError if nothing is found.
std::string scene_path(const std::string& name_or_path);

// Loads and compiles an MJCF file. Throws InputError naming the file and MuJoCo's message.
ModelPtr scene_load(const std::string& name_or_path);

DataPtr data_make(const mjModel* m);

// A digest (16 hex digits, util/hash.hpp) of the compiled model, MuJoCo's binary form of it: what
// the simulation is given, so an edit that compiles to the same model (a comment, the file moved)
// keeps it, and a geom moved by 1 cm changes it. A command log records it (grasp/command_source.hpp).
std::string scene_digest(const mjModel* m);

// "scene 'PATH'" for a model from scene_load, else "scene": errors about a scene's content (a
// missing joint, site, actuator) start with it, so they name the file.
std::string scene_name(const mjModel* m);
// The model's camera names, in id order.
std::vector<std::string> scene_cameras(const mjModel* m);

// Id of a named element, or InputError naming the scene file, the kind and the name.
int scene_id(const mjModel* m, mjtObj type, const std::string& name);

// Resets d to the keyframe `key` if the scene has it (e.g. "home"), else to qpos0; then mj_forward.
void scene_reset(const mjModel* m, mjData* d, const std::string& key = "home");

// First MuJoCo warning raised in d since the last reset, or empty. MuJoCo sets these instead of
// failing (bad qacc, contact buffer full, ...): a run must treat them as instability.
std::string scene_warning(const mjData* d);

// Empty if qpos and qvel are finite, else what is not. MuJoCo does not always warn first.
std::string scene_nonfinite(const mjModel* m, const mjData* d);

}  // namespace sa
