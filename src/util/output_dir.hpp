#pragma once
// A run's output directory, written as a whole. Files go into a temporary sibling directory that
// replaces DIR only when the run completes (commit); a run that fails or is interrupted leaves DIR
// exactly as it was, so results that were complete stay intact.
//
// sabench never deletes, replaces or moves anything it did not write. DIR may be missing, an empty
// directory, or an earlier sabench result: a directory holding the manifest ".sabench-run" (which
// commit() writes: every file and directory sabench put there, at any depth) and nothing that is
// not in it, or one written
// before the manifest existed (metrics.json with "experiment": "spray" or "grasp", and only
// regular *.csv, *.json and *.png files). Anything else (a file, a symbolic link, a directory with
// other contents) is refused with InputError before anything is written (output_dir_check).
//
// Interrupted: while an OutputDir exists, SIGINT, SIGTERM, SIGHUP and the other signals that end a
// process by default (SIGQUIT, SIGUSR1, ...; unless ignored) remove its temporary directory
// ".DIR.partial-PID" (async-signal-safe calls only), print one line, and then take their previous
// action (by default the process ends by the signal: exit 130 / 143 / 129 in a shell). A signal
// during commit() waits for the renames to finish; the new results are then complete, and the line
// says so. Only SIGKILL (or a crash) can leave the hidden siblings behind; the next OutputDir of the
// same DIR removes them (output_dir_remove_stale).
#include <signal.h>

#include <string>
#include <string_view>
#include <vector>

namespace sa {

// What an OutputDir replaces: a run's result (the rule above), or the committed reference (only
// compare --update: dir missing, empty or a reference; no manifest is written into it).
enum class OutputKind { Run, Reference };

class OutputDir {
 public:
  // Checks dir (output_dir_check), then creates the temporary directory next to it. Throws
  // InputError for a dir sabench may not replace, RuntimeError naming dir if the creation fails.
  explicit OutputDir(std::string dir, OutputKind kind = OutputKind::Run);
  ~OutputDir();  // unless committed: removes the temporary directory and the parents it created
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  // Path of a file inside the (temporary) directory.
  std::string file(const std::string& name) const;
  // Writes the manifest, then replaces dir with the temporary directory (renames; the old dir,
  // checked again first, is removed afterwards).
  void commit();
  const std::string& final_path() const { return dir_; }

 private:
  std::string dir_, tmp_;
  OutputKind kind_;
  std::vector<std::string> made_;  // parent directories this OutputDir created, deepest first
  bool existed_ = false;           // dir was there at the start: a dir that appears meanwhile is not replaced
  bool committed_ = false;
  int slot_ = -1;  // this directory's entry in the signal handler's table (-1: none)
};

// The manifest commit() writes into every run directory.
inline constexpr const char* kOutputManifest = ".sabench-run";

// --- The one rule for every path sabench writes ---
// Every output path (--out, --video, --report, merge --out, compare --update, the sweep's files)
// is checked here before anything runs, on its real path (symbolic links, ".", trailing slashes
// resolved): nothing is ever written inside the committed reference (a directory holding the
// REFERENCE marker that compare --update writes) but by compare --update itself; a user's file is
// never replaced (only a file of the format sabench writes there, or nothing); an output file's
// extension names its format.

// The committed reference's marker file, and the text it starts with (what makes it a reference:
// a user's own file named REFERENCE protects nothing).
inline constexpr const char* kReferenceMarker = "REFERENCE";
inline constexpr std::string_view kReferenceMarkerText = "The committed reference of `scripts/run`";

// The longest output path, made absolute (from the working directory, as sabench opens it): the
// system's PATH_MAX (4096) less room for the files sabench writes inside it; a name (a component)
// at most NAME_MAX (255), the last one at most 238 where sabench writes a hidden sibling beside it
// (".NAME.partial-PID" adds up to 17).
inline constexpr std::size_t kPathMax = 3840, kNameMax = 255, kOutputNameMax = 238;
// InputError "WHAT: ..." for a path no output may have: too long (which limit, the length found;
// sibling: its last name gets a hidden sibling, as --out and an output file do, else it is a file
// inside --out), only blanks, or holding a control character (a newline would split the lines of
// the messages, logs and listings that name it).
void output_path_check(const std::string& path, const std::string& what, bool sibling = true);

// The signals an OutputDir handles, and a sweep or merge stops on (harness/sweep_run.hpp
// SignalScope): those whose default action ends the process. SIGPIPE and SIGXFSZ main ignores.
inline constexpr int kStopSignals[] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGUSR1, SIGUSR2, SIGALRM, SIGXCPU};
inline constexpr int kNumStopSignals = sizeof(kStopSignals) / sizeof(kStopSignals[0]);

// "SIGINT", "SIGTERM", "SIGHUP", ... (the signals an OutputDir handles); async-signal-safe.
const char* signal_name(int sig);

// Holds SIGINT, SIGTERM, SIGHUP (and the others an OutputDir handles) in this thread for its lifetime; one that comes
// meanwhile acts when it ends. For what must finish once begun: commit's renames, and compare --update's report and its
// word of the new reference after the swap.
class SignalsBlocked {
 public:
  SignalsBlocked();
  ~SignalsBlocked();
  SignalsBlocked(const SignalsBlocked&) = delete;
  SignalsBlocked& operator=(const SignalsBlocked&) = delete;

 private:
  sigset_t old_{};
};

// The real absolute path: symbolic links of the existing part resolved, ".", ".." and trailing
// "/" removed.
std::string path_real(const std::string& path);
// The reference directory that holds path (path itself or an ancestor with the marker), or "".
std::string reference_holding(const std::string& path);
// InputError "WHAT is inside the committed reference 'ROOT' ..." when path is in one.
void output_refuse_reference(const std::string& path, const std::string& what);

// The earlier run result (a directory with the manifest, or a pre-manifest result) that holds
// path, path itself excluded, or "". InputError "WHAT is inside ..." when there is one: a file or
// directory added to another run's result would be lost or refused by the next run into it.
std::string result_holding(const std::string& path);
void output_refuse_result(const std::string& path, const std::string& what);

// The environment variable a sweep sets for each run it starts: that run's directory (resolved).
// Only that child writes inside the sweep; anything else there (another run's --out, a video, a
// report) would replace a run the sweep recorded, or be refused by its next resume.
inline constexpr const char* kSweepRunEnv = "SABENCH_SWEEP_RUN";
// The sweep directory (an ancestor with sweep.json, path itself excluded) that holds path, or "".
// InputError "WHAT is inside the sweep ..." when there is one and path is not the directory
// kSweepRunEnv names.
std::string sweep_holding(const std::string& path);
void output_refuse_sweep(const std::string& path, const std::string& what);

// Where path lies inside dir (both resolved): its relative path, or "" when it is not inside.
std::string path_inside(const std::string& dir, const std::string& path);

// What sabench writes as a single file: its extension, its signature at `offset` and its name.
struct FileFormat {
  std::string_view ext, magic;
  std::size_t offset;
  const char* name;
};
inline constexpr FileFormat kPngFormat{".png", {"\x89PNG\r\n\x1a\n", 8}, 0, "a PNG image"};  // PNG's signature
inline constexpr FileFormat kMp4Format{".mp4", "ftyp", 4, "an MP4 video"};
inline constexpr FileFormat kReportFormat{".md", "<!-- sabench compare report -->", 0, "a sabench compare report"};
// Whether the file at path begins as f's files do (its signature at f.offset).
bool file_has_format(const std::string& path, const FileFormat& f);

// Throws InputError (naming --out 'dir' and what is there) unless dir may be written as an
// OutputDir of that kind: missing (under existing directories or none), an empty directory, or an
// earlier sabench result (see above) / reference. No side effects.
void output_dir_check(const std::string& dir, OutputKind kind = OutputKind::Run);

// The first checks of any --out directory (a run's, a sweep's, a merge's): InputError if dir is
// empty, the root, under an existing file, inside the committed reference, or exists and is not a
// directory (a symbolic link to a directory counts as one when follow_link). Returns whether dir
// exists.
bool output_dir_exists(const std::string& dir, bool follow_link);

// For a single output file (render --out, --video, --report; `option` names it in messages):
// throws InputError unless path ends in f.ext, is outside any reference, and is missing (under
// directories) or a regular file of format f (what sabench wrote there). A device node, FIFO,
// socket, directory or symbolic link is never replaced.
void output_file_check(const std::string& path, const FileFormat& f, const std::string& option = "--out");

// A single output file (render --out, --video outside --out, compare --report), written as a whole
// as OutputDir writes a directory: output_file_check, then the missing parent directories are made
// and the file is written as tmp() inside the hidden directory ".NAME.partial-PID" beside it, which
// commit() moves into place. Unless committed (a failed run, an exception, SIGINT/SIGTERM/SIGHUP),
// nothing is left: neither the hidden directory nor the parents it made; path is as it was.
class OutputFile {
 public:
  OutputFile(std::string path, const FileFormat& f, std::string option);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  const std::string& tmp() const { return tmp_; }  // the file to write
  void commit();  // checked again (a file that appeared meanwhile is never replaced), then renamed

 private:
  std::string path_, option_, dir_, tmp_;
  const FileFormat& format_;
  std::vector<std::string> made_;
  bool existed_ = false;  // path was there at the start: a file that appears meanwhile is not replaced
  bool committed_ = false;
  int slot_ = -1;
};

// What --check runs for an output path that passed its checks: makes and removes again the hidden
// directory (and the missing parents) an OutputDir (file false) or OutputFile (file true) of path
// makes first, so a path the file system refuses (under /proc or /sys, a read-only mount, no
// permission) fails --check with the run's RuntimeError. Nothing is left.
void output_writable_check(const std::string& path, const std::string& option, bool file);

// Creates the missing parent directories of an output path; returns those it made, deepest first.
// RuntimeError naming the option ("--out", "--video") if that fails (leaving none of them).
std::vector<std::string> output_parents_make(const std::string& path, const std::string& option = "--out");
// Removes what output_parents_make made, each only while empty: a failed run leaves nothing.
void output_parents_remove(const std::vector<std::string>& made);

// What is at path, for messages: "a regular file", "a directory", "a FIFO", "a character device",
// "a block device", "a socket", "a symbolic link" (unless follow), or "nothing" (missing).
std::string path_kind(const std::string& path, bool follow = false);
// Whether path, or a link it is followed through, names a file descriptor (/dev/stdin, /dev/fd/N,
// /proc/self/fd/N): a file for one reading, not one that is read again by that name.
bool path_names_descriptor(const std::string& path);

// Cleans up after OutputDirs of processes that are gone (killed with SIGKILL) in directory
// `parent`: their hidden siblings ".NAME.partial-PID" and ".NAME.tmp-PID" (write_text_atomic's) are
// removed, ".NAME.old-PID" (killed between commit's two renames) is put back as NAME if NAME is
// missing, else removed. name empty: those of
// every NAME in parent (a sweep's runs/), else only NAME's. Live processes' siblings are kept.
void output_dir_remove_stale(const std::string& parent, const std::string& name = "");

// A message with every hidden partial path (".NAME.partial-PID/FILE" of an OutputDir, the file
// ".NAME.partial-PID/NAME" of an OutputFile) shown as the path the user gave ("NAME/FILE",
// "NAME"): what main prints (a failed write names the file, never sabench's hidden sibling).
std::string output_paths_shown(const std::string& text);

// Writes text to path, throwing RuntimeError naming the path (and the system's reason) when it
// cannot be written.
void write_text(const std::string& path, const std::string& text);

// Copies the file or directory tree at from to to (a file replaced, a directory made; a symbolic
// link copied as a link, never followed: it may loop or lead outside). RuntimeError naming both
// paths and the system's reason, also for a FIFO, device or socket in the tree. Not
// std::filesystem::copy: on a disk that fills mid-file it says "Input/output error" (libstdc++
// reports sendfile's short count as EIO), not "No space left on device".
void tree_copy(const std::string& from, const std::string& to);

}  // namespace sa
