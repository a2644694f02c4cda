// The environments' shared machinery (seat.hpp): the rendezvous between the episode's thread and
// Python's, the episode's thread, the action's checks and the seat arbiter.
#include "seat.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "util/error.hpp"
#include "util/keys.hpp"

namespace sa::py {

Array array_of(const std::vector<double>& v) { return Array(static_cast<pyb::ssize_t>(v.size()), v.data()); }

void Rendezvous::start() {
  std::lock_guard l(m_);
  turn_ = Turn::kEpisode;
  abort_ = false;
  error_ = nullptr;
}

void Rendezvous::ask() {
  std::unique_lock l(m_);
  turn_ = Turn::kPython;
  cv_.notify_all();
  cv_.wait(l, [&] { return turn_ == Turn::kEpisode || abort_; });
  if (abort_) throw Abort{};
}

void Rendezvous::end(std::exception_ptr error) {
  std::lock_guard l(m_);
  turn_ = Turn::kEnded;
  error_ = std::move(error);
  cv_.notify_all();
}

bool Rendezvous::wait(bool go) {
  std::unique_lock l(m_);
  if (go) turn_ = Turn::kEpisode;
  cv_.notify_all();
  cv_.wait(l, [&] { return turn_ != Turn::kEpisode; });
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
  return turn_ == Turn::kEnded;
}

void Rendezvous::abort() {
  std::lock_guard l(m_);
  abort_ = true;
  cv_.notify_all();
}

Seat::Seat(std::string seat, const std::vector<std::string>& seats) : seat_(std::move(seat)) {
  if (std::find(seats.begin(), seats.end(), seat_) == seats.end())
    throw InputError("seat '" + seat_ + "'" + did_you_mean(seat_, seats) + ": expected " + join(seats, " or "));
}

void Seat::spaces(std::vector<double> obs_lo, std::vector<double> obs_hi, std::vector<double> act_lo,
                  std::vector<double> act_hi) {
  obs_lo_ = std::move(obs_lo);
  obs_hi_ = std::move(obs_hi);
  act_lo_ = std::move(act_lo);
  act_hi_ = std::move(act_hi);
  obs_.assign(obs_lo_.size(), 0.0);
  act_.assign(act_lo_.size(), 0.0);
}

// One call at a time: two Python threads stepping one environment raced on the action and one
// waited for ever.
class Seat::InUse {
 public:
  InUse(Seat& s, const char* call) : s_(s) {
    if (s_.busy_.exchange(true))
      throw InputError(std::string(call) +
                       ": the environment is in use by another thread's call: one call at a time (an environment "
                       "is not thread-safe; give each thread its own)");
  }
  ~InUse() { s_.busy_ = false; }
  InUse(const InUse&) = delete;
  InUse& operator=(const InUse&) = delete;

 private:
  Seat& s_;
};

pyb::tuple Seat::reset(std::uint64_t seed) {
  const InUse in_use(*this, "reset");
  forked_check("reset");
  stop();
  pid_ = getpid();
  reward_ = 0;
  ended_ = false;
  start(seed);
  started_ = true;
  rv_.start();
  thread_ = std::thread([this] {
    const CLocale c;  // a new thread starts in the process's locale
    try {
      run();
      rv_.end(nullptr);
    } catch (const Rendezvous::Abort&) {
      rv_.end(nullptr);
    } catch (...) {
      rv_.end(std::current_exception());
    }
  });
  advance(false);
  return pyb::make_tuple(array_of(obs_), info());
}

pyb::tuple Seat::step(const Array& action) {
  const InUse in_use(*this, "step");
  if (!started_) throw InputError("step: no episode (none was started, or close ended it): call reset first");
  forked_check("step");
  if (ended_) throw InputError("step: the episode has ended (terminated or truncated): call reset");
  if (action.size() != static_cast<pyb::ssize_t>(act_.size()))
    throw InputError("step: action of " + std::to_string(action.size()) + " numbers: expected " +
                     std::to_string(act_.size()));
  const auto a = action.unchecked<1>();
  for (std::size_t i = 0; i < act_.size(); ++i) {
    const double v = a(static_cast<pyb::ssize_t>(i));
    if (!std::isfinite(v)) throw InputError("step: action[" + std::to_string(i) + "] is not finite");
    act_[i] = std::clamp(v, act_lo_[i], act_hi_[i]);  // the seat's bounds, as a gamepad's
  }
  advance(true);
  const double r = std::exchange(reward_, 0.0);
  const bool terminated = ended_ && done();
  return pyb::make_tuple(array_of(obs_), r, terminated, ended_ && !terminated, info());
}

void Seat::advance(bool go) {
  pyb::gil_scoped_release free;  // the episode's thread may run an arbiter written in Python
  try {
    ended_ = rv_.wait(go);
  } catch (...) {  // what the episode threw: it has ended
    ended_ = true;
    thread_.join();
    throw;
  }
  if (ended_) thread_.join();
}

void Seat::forked_check(const char* call) const {
  // os.fork copies no thread: the episode's is the parent's, and its lock and condition variable
  // are copied mid-use (a step waited for ever, a reset too).
  if (pid_ != 0 && pid_ != getpid())
    throw InputError(std::string(call) + ": this environment's episode runs in process " + std::to_string(pid_) +
                     ", not in this one (forked after its reset): make a new environment here");
}

void Seat::close() {
  const InUse in_use(*this, "close");
  stop();
}

void Seat::stop() {
  started_ = false;  // a step after close has no episode (it waited for ever for the stopped thread)
  if (!thread_.joinable()) return;
  if (pid_ != getpid()) {  // a forked copy: the thread is the parent's; this copy only lets it go
    static_cast<void>(new std::thread(std::move(thread_)));  // never joined nor destroyed (it would terminate)
    return;
  }
  rv_.abort();
  pyb::gil_scoped_release free;
  thread_.join();
}

// A nested class: it reaches the seat's observe and ask.
class Seat::Copilot final : public Arbiter {
 public:
  Copilot(Seat& s, const Modulation& mod) : s_(s), mod_(mod) {}
  const char* name() const override { return "python-seat"; }
  unsigned policy_need() const override { return kPolicyPoint; }
  void control(const ArbiterIn& in, ArbiterOut& out) override {
    s_.observe(in);
    s_.ask();
    out.u = Vec3(s_.act_[0], s_.act_[1], s_.act_[2]);
    out.g_A = out.u - g_H(mod_, in.h, in.phi);
    out.R = in.R_h;
  }

 private:
  Seat& s_;
  Modulation mod_;
};

std::unique_ptr<Arbiter> Seat::copilot(const Modulation& mod) { return std::make_unique<Copilot>(*this, mod); }

}  // namespace sa::py
