#pragma once
// One run as a child process (the sabench binary itself, e.g. `sabench spray ...`).
//
// Why processes and not in-process threads: Ipopt 3.11.9 with MUMPS 5.5 (Debian's build) is not
// safe to call from several threads at once (MUMPS keeps global state; Ipopt only serialises its
// MUMPS calls from 3.14 on, coin-or/Ipopt#733), and MuJoCo 2.2.2's model compiler swaps the
// process-wide mju_user_error/warning handlers while it runs. A worker thread per job slot drives
// a child process instead: each run gets its own mjModel, mjData, solver and OpenGL context, a
// crash stays inside its run, and the run is exactly what its recorded command line does by hand.
#include <sys/types.h>

#include <string>
#include <vector>

namespace sa {

struct ChildExit {
  int code = -1;   // exit status, or -1 if killed by a signal
  int signal = 0;  // the signal that ended it, or 0
  double wall_s = 0;
};

// Starts this same executable (/proc/self/exe; argv[0] is only its name) with stdout and stderr into log_path, in its
// own process group (so a terminal's Ctrl-C reaches only the sweep, which then stops its children), dying with the
// parent (PR_SET_PDEATHSIG). Throws RuntimeError if it cannot be started.
// sweep_run: the run directory a sweep's child writes, given to it as util/output_dir's kSweepRunEnv
// (only that child may write inside the sweep).
pid_t child_start(const std::vector<std::string>& argv, const std::string& log_path, const std::string& sweep_run = "");

// Runs the child as child_start does, with its stdout and stderr read into `output`, and waits
// for it (a short command: the configuration checks of a sweep).
struct ChildOutput {
  ChildExit exit;
  std::string output;
};
ChildOutput child_run(const std::vector<std::string>& argv);

// Waits for the child (blocking, restarted on EINTR).
ChildExit child_wait(pid_t pid, double started_s);

// SIGTERM to the child's process group.
void child_stop(pid_t pid);

// Seconds on the monotonic clock.
double now_s();

// This executable's path (/proc/self/exe), so children run the same binary.
std::string self_exe();

}  // namespace sa
