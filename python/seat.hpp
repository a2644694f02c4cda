#pragma once
// What the environments (grasp_env.cpp, spray_env.cpp; docs/python.md "The environment") share: the
// episode is the experiment's own Episode::run, unchanged, on a thread of its own that stops where
// the seat's action is needed (in a command source, an operator or the arbiter) until Python gives
// it. One side runs at a time, so results are those of a run with the same inputs. A Seat holds
// the spaces, the observation and the action, the reward of the step, and that thread.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <pybind11/numpy.h>

#include "arbiter/arbiter.hpp"
#include "bind.hpp"

namespace sa::py {

using Array = pyb::array_t<double>;
Array array_of(const std::vector<double>& v);

// Whose turn it is: the episode's thread or Python's.
class Rendezvous {
 public:
  struct Abort {};  // unwinds the episode's thread when the episode is dropped (reset, close)
  // Before the episode's thread starts: its turn.
  void start();
  // The episode's thread: the observation is ready; waits for the action. Throws Abort.
  void ask();
  // The episode's thread, last: the episode ended (error: what it threw).
  void end(std::exception_ptr error);
  // Python's thread: the episode runs on (go: the action is given) until it asks again or ends;
  // true if it ended. What the episode threw is thrown here.
  bool wait(bool go);
  void abort();

 private:
  enum class Turn { kEpisode, kPython, kEnded };
  std::mutex m_;
  std::condition_variable cv_;
  Turn turn_ = Turn::kEnded;
  bool abort_ = false;
  std::exception_ptr error_;
};

class Seat {
 public:
  // seat: the seat's name, one of `seats` (InputError naming them otherwise).
  Seat(std::string seat, const std::vector<std::string>& seats);
  virtual ~Seat() = default;  // a derived class calls close() in its destructor: the thread uses its members
  Seat(const Seat&) = delete;
  Seat& operator=(const Seat&) = delete;

  // A new episode of the trial seed; (obs, info).
  pyb::tuple reset(std::uint64_t seed);
  // One control cycle with the action (clipped into its bounds); (obs, reward, terminated, truncated, info).
  pyb::tuple step(const Array& action);
  void close();

  const std::vector<double>& act_lo() const { return act_lo_; }
  const std::vector<double>& act_hi() const { return act_hi_; }
  const std::vector<double>& obs_lo() const { return obs_lo_; }
  const std::vector<double>& obs_hi() const { return obs_hi_; }
  bool ended() const { return ended_; }

 protected:
  // The trial of seed anew, its seat (pilot() or copilot()) in place; the reward's terms reset.
  virtual void start(std::uint64_t seed) = 0;
  // On the episode's thread: the trial's run; after_cycle as its on_cycle adds to reward_.
  virtual void run() = 0;
  // Once ended: whether the episode ended by doing its task (terminated) rather than being cut
  // short (truncated: a time limit, an unstable simulation).
  virtual bool done() const = 0;
  virtual pyb::dict info() const = 0;
  // The arbiter's seat: the observation from what the arbiter is given.
  virtual void observe(const ArbiterIn& in) { (void)in; }

  // The arbiter whose u_t is Python's (the action's first three numbers), for start(): the
  // orientation goal the operator's, as direct control's; g_A = u_t - g_H(h_t). It asks the
  // task's policy for its point and step (kPolicyPoint), for the observation.
  std::unique_ptr<Arbiter> copilot(const Modulation& mod);
  // In a seat's command source or operator: obs_ is filled; waits until act_ holds the action.
  void ask() { rv_.ask(); }
  // Sets the spaces' bounds; obs_ and act_ sized to them.
  void spaces(std::vector<double> obs_lo, std::vector<double> obs_hi, std::vector<double> act_lo,
              std::vector<double> act_hi);

  std::string seat_;
  std::vector<double> obs_, act_;
  double reward_ = 0;  // over the step's cycle, from the derived class's on_cycle

 private:
  class Copilot;
  class InUse;
  void advance(bool go);
  void stop();
  void forked_check(const char* call) const;
  std::vector<double> obs_lo_, obs_hi_, act_lo_, act_hi_;
  bool started_ = false, ended_ = false;
  std::atomic<bool> busy_{false};  // a call of reset, step or close is running (InUse)
  int pid_ = 0;                    // the process whose thread_ runs the episode (os.fork copies none)
  std::thread thread_;
  Rendezvous rv_;
};

// The Python class of a Seat type T: reset, step, close and the spaces (a binding adds its own).
template <class T>
pyb::class_<T> bind_seat(pyb::module_& m, const char* name) {
  pyb::class_<T> c(m, name);
  c.def(pyb::init<const pyb::dict&, const std::string&>(), pyb::arg("config"), pyb::arg("seat"), InC())
      .def("reset", &T::reset, pyb::arg("seed"), InC())
      .def("step", &T::step, pyb::arg("action"), InC())
      .def("close", &T::close, InC())
      .def_property_readonly("action_low", &T::act_lo)
      .def_property_readonly("action_high", &T::act_hi)
      .def_property_readonly("observation_low", &T::obs_lo)
      .def_property_readonly("observation_high", &T::obs_hi);
  return c;
}

}  // namespace sa::py
