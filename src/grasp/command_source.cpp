#include "grasp/command_source.hpp"

#include <fcntl.h>
#include <linux/joystick.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "util/error.hpp"
#include "util/output_dir.hpp"

namespace sa {

namespace {
// One axis: dead zone (rescaled so the output starts at 0), saturation at full deflection.
double axis(double stick, double dead_zone) {
  const double a = std::clamp(stick, -1.0, 1.0);
  const double m = std::abs(a) < dead_zone ? 0.0 : (std::abs(a) - dead_zone) / (1 - dead_zone);
  return std::copysign(m, a);
}
}  // namespace

Vec3 Gamepad::velocity(const Vec3& stick) const {
  Vec3 v;
  for (int i = 0; i < 3; ++i) v[i] = axis(stick[i], dead_zone) * v_max;
  return v;
}

double Gamepad::yaw_rate(double twist) const { return axis(twist, dead_zone) * omega_max; }

SimulatedOperator::SimulatedOperator(const OperatorParams& p, const GraspScene& s, std::vector<int> order, double dt,
                                     std::uint64_t seed, const OperatorSetting& setting)
    : model_(p, s, std::move(order), dt, seed, setting.assist, setting.view_axis, setting.static_shapes, setting.route,
             setting.told_assists) {
  pad_.v_max = p.v_max;
  pad_.dead_zone = p.dead_zone;
  pad_.omega_max = p.omega_max;
}

bool SimulatedOperator::next(const OperatorView& view, GripCommand& c) {
  const OperatorCommand oc = model_.step(view);
  c.v = pad_.velocity(oc.stick);
  c.wz = pad_.yaw_rate(oc.twist);
  c.grip = oc.grip;
  return true;
}

namespace {

// How deep JSON text nests (brackets outside strings): a recorded config is a few levels deep, and
// a JSON value thousands deep would overflow the stack where it is destroyed or written.
int json_depth(const std::string& s) {
  int depth = 0, deepest = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return deepest;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

}  // namespace

CommandLog command_log_read(const std::string& path, double dt, double time_limit) {
  // The key operator.log, not only --log: a FIFO or a device would block the read forever.
  if (const std::string kind = path_kind(path, /*follow=*/true); kind != "a regular file" && kind != "nothing")
    throw InputError("command log '" + text_cut(path, 400) + "' is " + kind +
                     ": expected a regular file (a CSV command log)");
  std::ifstream in(path);
  if (!in) throw InputError("command log '" + text_cut(path, 400) + "': cannot open: " + std::strerror(errno));
  CommandLog log;
  std::vector<LogRow>& rows = log.rows;
  std::string line;
  int no = 0;
  bool header = false;
  std::size_t cols = 5;
  std::string prev_t;  // the previous row's time as written
  // The first cycle whose start a row has reached (LogReplay::next): of rows with one, the last applies.
  const auto first_cycle = [dt](double t) { return std::ceil((t - kLogEps) / dt); };
  const auto fail = [&](const std::string& what) {
    throw InputError("command log " + text_cut(path, 400) + ":" + std::to_string(no) + ": " + what);
  };
  while (std::getline(in, line)) {
    ++no;
    if (no == 1 && line.rfind("\xef\xbb\xbf", 0) == 0) line.erase(0, 3);  // a UTF-8 byte-order mark, as TOML allows
    line = trim(line);
    for (const auto& [tag, into] : {std::pair{kLogGiven, &log.given}, std::pair{kLogConfig, &log.config}}) {
      const std::string t = trim(tag);
      if (line.rfind(t, 0) != 0) continue;
      const std::string text = line.substr(t.size());
      if (json_depth(text) > 32)
        fail("'" + t + "': the JSON nests deeper than 32 levels (a recorded config has a few)");
      *into = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
      if (!into->is_object())
        fail("'" + t +
             "' is not followed by a JSON object on its line (what sabench records there); remove the "
             "line to replay the log without the config it names");
    }
    if (const std::string t = trim(kLogScene); line.rfind(t, 0) == 0) {
      log.scene_digest = trim(line.substr(t.size()));
      if (log.scene_digest.size() != 16 || log.scene_digest.find_first_not_of("0123456789abcdef") != std::string::npos)
        fail("'" + t + "' is followed by '" + text_cut(log.scene_digest, 40) +
             "': expected 16 hex digits (what sabench records there); remove the line to replay the log without it");
    }
    if (line.rfind("# sabench command log", 0) == 0 && log.about.empty()) log.about = line.substr(2);
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      std::string h;
      for (char ch : line)
        if (ch != ' ') h += ch;
      if (h != "t,vx,vy,vz,grip" && h != "t,vx,vy,vz,grip,wz")
        fail("header '" + text_cut(line) + "': expected 't,vx,vy,vz,grip' or 't,vx,vy,vz,grip,wz'");
      cols = h.size() > 15 ? 6 : 5;
      header = true;
      continue;
    }
    std::vector<std::string> f;
    // Every comma separates (getline would drop a trailing empty value: "0,0,0,0,0," is 6 values).
    for (std::size_t a = 0;;) {
      const std::size_t b = line.find(',', a);
      f.push_back(trim(line.substr(a, b == std::string::npos ? std::string::npos : b - a)));
      if (b == std::string::npos) break;
      a = b + 1;
    }
    if (f.size() != cols)
      fail("row '" + text_cut(line) + "': expected " + std::to_string(cols) + " comma-separated values " +
           (cols == 6 ? "t,vx,vy,vz,grip,wz" : "t,vx,vy,vz,grip") + ", got " + std::to_string(f.size()));
    double val[6] = {0, 0, 0, 0, 0, 0};
    static const char* const names[6] = {"t", "vx", "vy", "vz", "grip", "wz"};
    for (std::size_t i = 0; i < cols; ++i) {
      if (i == 4) continue;  // the grip, below
      // strtod, not stod: stod rejects a subnormal (ERANGE on underflow), which the writer's 17
      // digits can produce, and calls 1e999 "not a number". Hex floats are strtod's, not a log's.
      errno = 0;
      char* end = nullptr;
      val[i] = std::strtod(f[i].c_str(), &end);
      if (f[i].empty() || end != f[i].c_str() + f[i].size() || f[i].find_first_of("xX") != std::string::npos)
        fail(std::string(names[i]) + " '" + text_cut(f[i]) + "': expected a number");
      if (errno == ERANGE && std::abs(val[i]) > 1)
        fail(std::string(names[i]) + " '" + text_cut(f[i]) + "': out of range: expected a finite number");
      if (!std::isfinite(val[i])) fail(std::string(names[i]) + " '" + text_cut(f[i]) + "': expected a finite number");
    }
    if (f[4] != "0" && f[4] != "1") fail("grip '" + text_cut(f[4]) + "': expected 0 (open) or 1 (closed)");
    LogRow r{val[0], Vec3(val[1], val[2], val[3]), f[4] == "1", val[5]};
    if (r.t < 0) fail("t " + text_cut(f[0]) + ": expected a time >= 0 s");
    if (!rows.empty() && r.t < rows.back().t)
      fail("t " + text_cut(f[0]) + " goes backwards (previous row t " + text_cut(prev_t) +
           "): expected non-decreasing times");
    prev_t = f[0];
    if (dt > 0 && !rows.empty() && first_cycle(rows.back().t) == first_cycle(r.t)) rows.back() = r;
    else rows.push_back(r);
    if (r.t > time_limit) break;
  }
  if (!header)
    throw InputError("command log " + text_cut(path, 400) + ":" + std::to_string(no) +
                     (no == 0 ? ": empty file" : ": only comments or blank lines") +
                     ": expected the header 't,vx,vy,vz,grip' and rows");
  if (rows.empty())
    throw InputError("command log " + text_cut(path, 400) + ":" + std::to_string(no) +
                     ": no rows after the header: expected at least one t,vx,vy,vz,grip row");
  return log;
}

std::vector<LogRow> command_log_load(const std::string& path) { return command_log_read(path).rows; }

std::string command_log_format(const std::vector<LogRow>& rows, const CommandLog& log) {
  std::ostringstream os;
  os.precision(17);
  // One line each: a newline in the about text would end the comment.
  if (!log.about.empty() && log.about.find_first_of("\r\n") == std::string::npos) os << "# " << log.about << '\n';
  if (log.given.is_object()) os << kLogGiven << log.given.dump() << '\n';
  if (log.config.is_object()) os << kLogConfig << log.config.dump() << '\n';
  if (!log.scene_digest.empty()) os << kLogScene << log.scene_digest << '\n';
  // The yaw column only for a log that turned the gripper: a translation-only log stays as before.
  const bool yaw = std::any_of(rows.begin(), rows.end(), [](const LogRow& r) { return r.wz != 0; });
  os << (yaw ? "t,vx,vy,vz,grip,wz\n" : "t,vx,vy,vz,grip\n");
  for (const LogRow& r : rows) {
    os << r.t << ',' << r.v.x() << ',' << r.v.y() << ',' << r.v.z() << ',' << (r.grip ? 1 : 0);
    if (yaw) os << ',' << r.wz;
    os << '\n';
  }
  return os.str();
}

LogReplay::LogReplay(std::vector<LogRow> rows, double dt) : rows_(std::move(rows)), dt_(dt) {}

bool LogReplay::next(const OperatorView& view, GripCommand& c) {
  const double eps = kLogEps;
  if (rows_.empty() || view.t > rows_.back().t + dt_ - eps) return false;
  while (i_ + 1 < rows_.size() && rows_[i_ + 1].t <= view.t + eps) ++i_;
  if (rows_[i_].t > view.t + eps) {  // before the first row
    c = GripCommand{};
    return true;
  }
  c.v = rows_[i_].v;
  c.wz = rows_[i_].wz;
  c.grip = rows_[i_].grip;
  return true;
}

JoystickSource::JoystickSource(const JoystickOptions& o) : o_(o) {
  const std::string what = "joystick '" + o.device + "'";
  fd_ = ::open(o.device.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0)
    throw InputError(what + ": cannot open: " + std::strerror(errno) +
                     " (expected a Linux joystick device such as /dev/input/js0)");
  struct stat st {};
  std::string refused;
  if (::fstat(fd_, &st) != 0) {
    refused = std::string("cannot stat: ") + std::strerror(errno);
  } else if (S_ISFIFO(st.st_mode)) {
    n_axes_ = n_buttons_ = 256;  // js_event.number is 8 bits
  } else {
    std::uint32_t version = 0;
    std::uint8_t axes = 0, buttons = 0;
    if (!S_ISCHR(st.st_mode)) refused = "not a device";
    else if (::ioctl(fd_, JSIOCGVERSION, &version) != 0)
      refused = std::string("a character device that does not answer the joystick API (JSIOCGVERSION: ") +
                std::strerror(errno) + ")";
    else if (::ioctl(fd_, JSIOCGAXES, &axes) != 0 || ::ioctl(fd_, JSIOCGBUTTONS, &buttons) != 0)
      refused = std::string("a joystick whose axes and buttons cannot be read (") + std::strerror(errno) + ")";
    n_axes_ = axes;
    n_buttons_ = buttons;
  }
  if (!refused.empty()) {
    ::close(fd_);
    fd_ = -1;
    throw InputError(what + ": not a joystick: " + refused +
                     " (expected a Linux joystick device such as /dev/input/js0)");
  }
  // Axes beyond what the device has (or this source holds) would read 0 for ever; buttons beyond it never come.
  const int max_axes = std::min(n_axes_, static_cast<int>(axis_.size()));
  std::string bad;
  for (int i = 0; i < 3; ++i)
    if (o.axes[i] < 0 || o.axes[i] >= max_axes)
      bad = "operator.joystick.axes names axis " + std::to_string(o.axes[i]) + ", it has axes 0 to " +
            std::to_string(max_axes - 1);
  if (o.yaw_axis >= max_axes)
    bad = "operator.joystick.yaw_axis names axis " + std::to_string(o.yaw_axis) + ", it has axes 0 to " +
          std::to_string(max_axes - 1);
  for (const auto& [key, b] : {std::pair{"operator.joystick.grip_button", o.grip_button},
                               std::pair{"operator.joystick.end_button", o.end_button}})
    if (b < 0 || b >= n_buttons_)
      bad = std::string(key) + " is button " + std::to_string(b) + ", it has buttons 0 to " +
            std::to_string(n_buttons_ - 1);
  if (max_axes == 0) bad = "it reports no axes";
  if (!bad.empty()) {
    ::close(fd_);
    fd_ = -1;
    throw InputError(what + " has " + std::to_string(n_axes_) + " axes and " + std::to_string(n_buttons_) +
                     " buttons: " + bad);
  }
}

JoystickSource::~JoystickSource() {
  if (fd_ >= 0) ::close(fd_);
}

bool JoystickSource::next(const OperatorView&, GripCommand& c) {
  js_event e{};
  for (int k = 0; k < kMaxEvents; ++k) {
    const ssize_t n = ::read(fd_, &e, sizeof(e));
    if (n != static_cast<ssize_t>(sizeof(e))) {
      if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)
        throw RuntimeError("joystick '" + o_.device + "': read failed: " + std::strerror(errno));
      break;
    }
    const int type = e.type & ~JS_EVENT_INIT;
    if (type == JS_EVENT_AXIS && e.number < axis_.size()) axis_[e.number] = e.value / 32767.0;
    if (type == JS_EVENT_BUTTON && e.value == 1 && !(e.type & JS_EVENT_INIT)) {
      if (e.number == o_.grip_button) grip_ = !grip_;
      if (e.number == o_.end_button) ended_ = true;
    }
  }
  Vec3 stick;
  for (int i = 0; i < 3; ++i) stick[i] = o_.signs[i] * axis_[static_cast<std::size_t>(o_.axes[i])];
  c.v = o_.pad.velocity(stick);
  c.wz = o_.yaw_axis >= 0 ? o_.pad.yaw_rate(o_.yaw_sign * axis_[static_cast<std::size_t>(o_.yaw_axis)]) : 0.0;
  c.grip = grip_;
  return !ended_;
}

}  // namespace sa
