#include "robot/scene.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <mutex>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include <mujoco/mjxmacro.h>

#include "util/data_dir.hpp"
#include "util/hash.hpp"
#include "util/error.hpp"
#include "util/output_dir.hpp"

namespace sa {

namespace fs = std::filesystem;

namespace {

// The file each loaded model came from. mjModel has no field for it, and the checks that find a
// scene's content wrong (arm_make, scene_id, ...) get only the model. Sweeps load scenes on
// several threads, hence the lock.
std::mutex g_names_lock;
std::map<const mjModel*, std::string> g_names;

// Which element row i of a model array with nr rows belongs to, for the message ("geom 'wall'").
std::string element_name(const mjModel* m, const std::string& nr, int i) {
  static const std::map<std::string, std::pair<mjtObj, const char*>> kinds = {
      {"nbody", {mjOBJ_BODY, "body"}},       {"njnt", {mjOBJ_JOINT, "joint"}},
      {"ngeom", {mjOBJ_GEOM, "geom"}},       {"nsite", {mjOBJ_SITE, "site"}},
      {"ncam", {mjOBJ_CAMERA, "camera"}},    {"nlight", {mjOBJ_LIGHT, "light"}},
      {"neq", {mjOBJ_EQUALITY, "equality"}}, {"ntendon", {mjOBJ_TENDON, "tendon"}},
      {"nu", {mjOBJ_ACTUATOR, "actuator"}},  {"nsensor", {mjOBJ_SENSOR, "sensor"}},
      {"nkey", {mjOBJ_KEY, "keyframe"}},     {"npair", {mjOBJ_PAIR, "pair"}},
      {"nhfield", {mjOBJ_HFIELD, "hfield"}}};
  if (nr == "nv") return element_name(m, "njnt", m->dof_jntid[i]);
  const auto it = kinds.find(nr);
  if (it == kinds.end()) return {};
  const char* name = mj_id2name(m, it->second.first, i);
  return std::string(it->second.second) + " " + (name && *name ? "'" + std::string(name) + "'" : std::to_string(i));
}

// MuJoCo 2.2.2 compiles nan and inf in an attribute (a warning for NaN, nothing for inf) into a
// model whose rays and contacts then quietly miss: a wall at nan sprays nothing "off the wall".
// Every real number of the compiled model must be finite; the message names the element and field.
void model_finite_check(const mjModel* m, const std::string& path) {
  const auto fail = [&](const std::string& where, const char* field, double v) {
    std::ostringstream value;
    value << v;
    throw InputError("key 'scene': scene '" + text_cut(path) + "': " + (where.empty() ? "" : where + ": ") + field +
                     " is " + value.str() + ": expected finite numbers");
  };
#define X(type, name) \
  if (!std::isfinite(m->opt.name)) fail("option", #name, m->opt.name);
  MJOPTION_FLOATS
#undef X
#define X(name, n)              \
  for (int k = 0; k < (n); ++k) \
    if (!std::isfinite(m->opt.name[k])) fail("option", #name, m->opt.name[k]);
  MJOPTION_VECTORS
#undef X
  MJMODEL_POINTERS_PREAMBLE(m)
#define X(type, name, nr, nc)                                                                                       \
  if constexpr (std::is_same_v<type, mjtNum>) {                                                                     \
    const long cols = (nc);                                                                                         \
    for (long k = 0; k < long(m->nr) * cols; ++k)                                                                   \
      if (!std::isfinite(double(m->name[k]))) fail(element_name(m, #nr, int(k / cols)), #name, double(m->name[k])); \
  }
  MJMODEL_POINTERS
#undef X
}

}  // namespace

void scene_delete(mjModel* m) {
  if (!m) return;
  {
    std::lock_guard<std::mutex> lock(g_names_lock);
    g_names.erase(m);
  }
  mj_deleteModel(m);
}

std::string scene_name(const mjModel* m) {
  std::lock_guard<std::mutex> lock(g_names_lock);
  const auto it = g_names.find(m);
  return it == g_names.end() ? "scene" : "scene '" + it->second + "'";
}

std::string scene_path(const std::string& name_or_path) {
  // error_code forms: a name too long for the file system is "no such scene", not an exception.
  std::error_code ec;
  const std::string shown = text_cut(name_or_path);
  if (fs::is_regular_file(name_or_path, ec)) return name_or_path;
  if (ec == std::errc::filename_too_long)
    throw InputError("key 'scene': '" + shown + "' is too long for a file name (" + ec.message() + ")");
  const std::string dir = data_dir() + "/scenes";
  for (const std::string& candidate : {dir + "/" + name_or_path, dir + "/" + name_or_path + ".xml"}) {
    if (fs::is_regular_file(candidate, ec)) return candidate;
  }
  // Something that exists but is no file (a directory, a device, a FIFO) is named as what it is.
  if (const std::string kind = path_kind(name_or_path, /*follow=*/true); kind != "nothing")
    throw InputError("key 'scene': scene '" + shown + "' is " + kind + ": expected an MJCF .xml file or a scene name");
  // The loadable scenes: the .xml files no other one includes (gripper.xml, nozzle.xml, ... are parts).
  std::vector<std::string> files;
  std::set<std::string> included;
  const std::regex include_re(R"re(<include\s+file\s*=\s*"([^"]+)")re");
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.path().extension() != ".xml" || !e.is_regular_file(ec)) continue;
    files.push_back(e.path().filename().string());
    std::ifstream in(e.path());
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (std::sregex_iterator m(text.begin(), text.end(), include_re), end; m != end; ++m)
      included.insert(fs::path((*m)[1].str()).filename().string());
  }
  std::sort(files.begin(), files.end());
  std::string names;
  for (const auto& f : files)
    if (!included.count(f)) names += (names.empty() ? "" : ", ") + fs::path(f).stem().string();
  throw InputError("key 'scene': scene '" + shown + "': no such file (nor in " + dir +
                   "/); expected an MJCF .xml path or a scene name (" + names + ")");
}

namespace {

// The values of attribute `name` in XML text (name="X"), by a plain scan: std::regex is slow and
// recursive on a large scene.
std::vector<std::string> attribute_values(const std::string& text, const std::string& name) {
  std::vector<std::string> out;
  for (std::size_t at = text.find(name); at != std::string::npos; at = text.find(name, at + 1)) {
    if (at > 0 && (std::isalnum(static_cast<unsigned char>(text[at - 1])) || text[at - 1] == '_')) continue;
    std::size_t i = at + name.size();
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    if (i >= text.size() || text[i] != '=') continue;
    for (++i; i < text.size() && std::isspace(static_cast<unsigned char>(text[i]));) ++i;
    if (i >= text.size() || text[i] != '"') continue;
    const std::size_t close = text.find('"', i + 1);
    if (close == std::string::npos) break;
    out.push_back(text.substr(i + 1, close - i - 1));
  }
  return out;
}

// The files a scene names (include, mesh, texture, ... file="X"; MuJoCo 2.2.2 takes X relative to
// the main file's directory, after meshdir, texturedir or assetdir): one that exists and is no
// regular file or directory is refused before MuJoCo opens it (a FIFO there hung the load for ever).
void scene_files_check(const std::string& path) {
  const std::string base = fs::path(path).parent_path().string();
  std::vector<std::string> scene_files{path};  // the scene and the files it includes, each once, as found
  std::set<std::string> seen{path};
  std::vector<std::string> dirs{""};  // where a file= is looked for: the scene's directory, its meshdir, ...
  for (std::size_t i = 0; i < scene_files.size(); ++i) {
    std::ifstream in(scene_files[i]);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (const char* d : {"meshdir", "texturedir", "assetdir"})
      for (const auto& v : attribute_values(text, d)) dirs.push_back(v);
    for (const auto& v : attribute_values(text, "file")) {
      if (v.empty()) continue;
      for (const std::string& dir : dirs) {
        const std::string f = (base.empty() ? "" : base + "/") + (dir.empty() ? "" : dir + "/") + v;
        const std::string kind = path_kind(f, /*follow=*/true);
        if (kind == "a regular file" && fs::path(f).extension() == ".xml" && seen.insert(f).second)
          scene_files.push_back(f);  // an included file names files too
        else if (kind != "nothing" && kind != "a regular file" && kind != "a directory")
          throw InputError("key 'scene': scene '" + text_cut(path) + "': file '" + text_cut(f) + "' (named in '" +
                           text_cut(scene_files[i]) + "') is " + kind + ": expected a regular file");
      }
    }
  }
}

}  // namespace

ModelPtr scene_load(const std::string& name_or_path) {
  const std::string path = scene_path(name_or_path);
  scene_files_check(path);
  // A file there that cannot be read: the system's reason (MuJoCo says XML_ERROR_FILE_NOT_FOUND).
  errno = 0;
  if (!std::ifstream(path))
    throw InputError("key 'scene': scene '" + text_cut(path) + "': cannot read" +
                     (errno ? std::string(": ") + std::strerror(errno) : std::string()));
  char error[1000] = "";
  ModelPtr m(mj_loadXML(path.c_str(), nullptr, error, sizeof(error)));
  if (!m) {
    std::string msg(error);
    while (!msg.empty() && (msg.back() == '\n' || msg.back() == ' ')) msg.pop_back();
    for (char& c : msg)
      if (c == '\n') c = ' ';
    throw InputError("key 'scene': scene '" + path + "': not a valid MJCF model: " + msg);
  }
  model_finite_check(m.get(), path);
  std::lock_guard<std::mutex> lock(g_names_lock);
  g_names[m.get()] = path;
  return m;
}

std::string scene_digest(const mjModel* m) {
  std::string bytes(static_cast<std::size_t>(mj_sizeModel(m)), '\0');
  mj_saveModel(m, nullptr, bytes.data(), static_cast<int>(bytes.size()));
  return hash_hex(bytes);
}

DataPtr data_make(const mjModel* m) {
  DataPtr d(mj_makeData(m));
  if (!d) throw RuntimeError("mj_makeData failed (out of memory?)");
  return d;
}

int scene_id(const mjModel* m, mjtObj type, const std::string& name) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) {
    const char* kind = type == mjOBJ_SITE       ? "site"
                       : type == mjOBJ_JOINT    ? "joint"
                       : type == mjOBJ_BODY     ? "body"
                       : type == mjOBJ_GEOM     ? "geom"
                       : type == mjOBJ_CAMERA   ? "camera"
                       : type == mjOBJ_ACTUATOR ? "actuator"
                       : type == mjOBJ_KEY      ? "keyframe"
                                                : "element";
    // What it has: a camera or keyframe is the user's choice (render.camera, render.keyframe).
    const int n = type == mjOBJ_SITE       ? m->nsite
                  : type == mjOBJ_JOINT    ? m->njnt
                  : type == mjOBJ_BODY     ? m->nbody
                  : type == mjOBJ_GEOM     ? m->ngeom
                  : type == mjOBJ_CAMERA   ? m->ncam
                  : type == mjOBJ_ACTUATOR ? m->nu
                  : type == mjOBJ_KEY      ? m->nkey
                                           : 0;
    std::string names;
    int named = 0;
    for (int i = 0; i < n; ++i)
      if (const char* s = mj_id2name(m, type, i); s && *s && ++named <= 10)
        names += (names.empty() ? "" : ", ") + std::string(s);
    throw InputError(scene_name(m) + " has no " + kind + " named '" + text_cut(name) + "': expected " +
                     (named == 0
                          ? std::string("none (it has no named ") + kind + ")"
                          : "one of " + names + (named > 10 ? ", ... (" + std::to_string(named) + " in all)" : "")));
  }
  return id;
}

void scene_reset(const mjModel* m, mjData* d, const std::string& key) {
  const int k = key.empty() ? -1 : mj_name2id(m, mjOBJ_KEY, key.c_str());
  if (k >= 0) mj_resetDataKeyframe(m, d, k);
  else mj_resetData(m, d);
  mj_forward(m, d);
}

std::string scene_warning(const mjData* d) {
  static const char* const names[mjNWARNING] = {"inertia matrix too close to singular",
                                                "contact buffer full",
                                                "constraint buffer full",
                                                "visual buffer full",
                                                "bad qpos (NaN or huge)",
                                                "bad qvel (NaN or huge)",
                                                "bad qacc (NaN or huge)",
                                                "bad ctrl (NaN or huge)"};
  // No time in the message: on bad qpos/qvel/qacc MuJoCo has already reset d (time 0 again);
  // the caller knows the cycle.
  for (int i = 0; i < mjNWARNING; ++i) {
    if (d->warning[i].number == 0) continue;
    const bool dof = i == mjWARN_BADQPOS || i == mjWARN_BADQVEL || i == mjWARN_BADQACC;
    return std::string("MuJoCo warning: ") + names[i] + (dof ? " at dof " : " (info ") +
           std::to_string(d->warning[i].lastinfo) + (dof ? "" : ")");
  }
  return {};
}

std::string scene_nonfinite(const mjModel* m, const mjData* d) {
  for (int i = 0; i < m->nq; ++i)
    if (!std::isfinite(d->qpos[i])) return "simulation state is not finite (qpos)";
  for (int i = 0; i < m->nv; ++i)
    if (!std::isfinite(d->qvel[i])) return "simulation state is not finite (qvel)";
  return {};
}

std::vector<std::string> scene_cameras(const mjModel* m) {
  std::vector<std::string> names;
  names.reserve(static_cast<std::size_t>(m->ncam));
  for (int i = 0; i < m->ncam; ++i) names.emplace_back(mj_id2name(m, mjOBJ_CAMERA, i));
  return names;
}

}  // namespace sa
