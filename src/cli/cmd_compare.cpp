// sabench compare: a fresh reproduce against the committed reference, as a table and a verdict
// (exit 0: match, 1: differ); --update writes the fresh run's reference (harness/compare.hpp).
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/common.hpp"
#include "harness/compare.hpp"
#include "util/data_dir.hpp"
#include "util/error.hpp"
#include "util/output_dir.hpp"

namespace sa {

namespace {

struct CompareArgs {
  std::string fresh, ref, report;  // ref "": the data directory's results/
  CompareOptions o;
  bool update = false;
};

// The committed reference: results/ of sabench's data directory (util/data_dir.hpp), so that compare
// finds it from any working directory, in a checkout's build or an installed copy.
std::string default_reference() {
  std::string r = data_dir() + "/results";
  if (!std::filesystem::is_directory(r))
    throw InputError("compare: no reference given, and sabench's data directory " + data_dir() +
                     " has no results/: give the reference root as the second argument");
  return r;
}

void run_compare(CompareArgs a) {
  if (a.ref.empty()) a.ref = default_reference();
  compare_root_check(a.fresh);
  // Every path this writes is checked before anything is compared or written (exit 2 writes nothing).
  if (!a.report.empty()) output_file_check(a.report, kReportFormat, "--report");
  if (a.update) output_dir_check(a.ref, OutputKind::Reference);
  compare_root_check(a.ref);
  if (a.update && !a.report.empty() && !path_inside(a.ref, a.report).empty())
    throw InputError("--report '" + a.report + "' is inside the reference '" + a.ref +
                     "' that --update writes: give a path outside it; nothing was changed");
  if (!a.update && path_real(a.fresh) == path_real(a.ref))
    throw InputError("compare: the run '" + a.fresh + "' and the reference '" + a.ref +
                     "' are the same directory: a run matches itself; give the reference root as the second argument");
  // Read under each sweep's lock, as merge reads its inputs: a sweep still writing is refused.
  const DirLock ref_lock = reference_lock(a.ref, a.update);  // one compare --update at a time
  const std::vector<DirLock> reading = compare_lock(a.fresh), reading_ref = compare_lock(a.ref);
  // The report is written beside its path from the start, and moved into place at the end.
  const std::unique_ptr<OutputFile> report =
      a.report.empty() ? nullptr : std::make_unique<OutputFile>(a.report, kReportFormat, "--report");
  const auto report_text = [&](const std::string& md) {
    if (report)
      write_text(report->tmp(),
                 std::string(kReportFormat.magic) + "\n# " + a.fresh + " against the reference " + a.ref + "\n\n" + md);
  };
  // With --update, the report is written before the swap and moved into place with it, and the
  // update said, before a signal can stop sabench: never a new reference without a word of it.
  const auto update = [&] {
    reference_write(a.fresh, a.ref, [&] {
      std::cout << "compare --update: " << a.ref << " is now the reference of " << a.fresh << "\n" << std::flush;
      try {
        if (report) report->commit();
      } catch (const std::exception& e) {
        throw RuntimeError("compare --update: the reference '" + a.ref + "' is updated (complete, in place), but " +
                           e.what());
      }
    });
  };
  if (a.update && !std::filesystem::exists(a.ref)) {  // the first reference: nothing to compare with
    report_text("No reference existed at " + a.ref + ": nothing was compared; compare --update made " + a.fresh +
                " the reference.\n");
    update();
    return;
  }
  const Comparison c = reference_compare(a.fresh, a.ref, a.o);
  const std::string md = c.markdown();
  std::cout << "Results of " << a.fresh << " against the reference " << a.ref << ":\n\n" << md;
  report_text(md);
  if (a.update) update();
  else if (report) report->commit();
  std::cout.flush();
  if (!a.update && !c.matches()) std::exit(kExitRuntime);
}

}  // namespace

namespace {

void add_compare_command(CLI::App& app) {
  auto args = std::make_shared<CompareArgs>();
  CLI::App* cmd = app.add_subcommand("compare", "Compare a reproduce output with the committed reference (results/)");
  cmd->add_option("fresh", args->fresh, "A reproduce output root (sabench reproduce --out DIR)")
      ->required()
      ->type_name("DIR");
  cmd->add_option("reference", args->ref,
                  "The reference root (default: results/ of sabench's data directory, the checkout or the "
                  "installed share/sabench, whatever the working directory)")
      ->type_name("DIR");
  cmd->add_option("--rel-tol", args->o.rel_tol,
                  "Relative tolerance for values (floating point of another CPU or build)")
      ->check(number_arg(0, 1))
      ->capture_default_str();
  cmd->add_option("--timing-band", args->o.timing_band, "Timings within this factor of the reference count as in band")
      ->check(number_arg(1, 1e6))
      ->capture_default_str();
  cmd->add_option("--report", args->report,
                  "Also write the table to this Markdown file (.md; new, or a report sabench wrote)")
      ->check(path_arg(true));
  cmd->add_flag("--update", args->update, "Make the fresh run the reference (writes only the reference's files)");
  cmd->footer(
      "Examples:\n  sabench compare out/reproduce            (against the committed results/)\n"
      "  sabench compare out/reproduce --report out/compare.md\n"
      "Exit 0: the results match; 1: they differ (the table says where). Writes nothing unless --report or "
      "--update.");
  cmd->callback([args] { run_compare(*args); });
}

const bool registered = Registry<SubcommandDef>::add({"compare", add_compare_command});

}  // namespace

}  // namespace sa
