/*
 * All of a run's outputs, or none of them.
 *
 * A tool registers every destination before it starts the work (OutputFiles::add), checks them all at once
 * (validate: no file named twice, at most one standard output, every directory there and writable), writes each
 * output to its own temporary file next to the target (write), and renames them all onto their targets only when
 * every one of them succeeded (commit). If anything fails before commit, or the process is stopped by SIGINT,
 * SIGTERM, SIGHUP or SIGPIPE, the temporary files are removed and no target has changed.
 *
 *   io::OutputFiles outputs;
 *   const auto kept = outputs.add("OUTPUT", output_path);       // "-" is standard output
 *   const auto removed = outputs.add("--removed", removed_path); // "" = not requested: write() skips it
 *   outputs.validate();                                         // before reading the input
 *   ...
 *   outputs.write(removed, [&](std::ostream& os) { io::writePCD(os, removed_cloud); });
 *   outputs.write(kept, [&](std::ostream& os) { io::writePCD(os, kept_cloud); });  // stdout best last (streamed)
 *   outputs.commit();
 *
 * Rules (docs/tools.md, "Outputs"):
 *  - A symbolic link is followed: the file it points to is written (as cp and PCL do), the link stays.
 *  - A destination that is a device or a FIFO (/dev/null, a named pipe) is written in place, like standard output:
 *    it cannot be renamed onto, so it is not covered by "all or none".
 *  - Every failure names the user's path (never a temporary name) and the cause ("no space left on device",
 *    "permission denied", "is a directory", ...).
 */
#pragma once

#include "pcl_haptic/io/pcd_stream.h"

#include <cstddef>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace pcl_haptic {
namespace io {

/// Outputs that contradict each other: the same file named twice, two outputs on standard output. A usage error
/// (exit 2 in the tools), unlike OutputError for a destination that cannot be written (exit 1).
class OutputConflictError : public OutputError {
 public:
  using OutputError::OutputError;
};

class OutputFiles {
 public:
  /// Fills an output. It may throw (OutputError or anything else): the output set then fails as a whole.
  using Writer = std::function<void(std::ostream&)>;

  /// Identifies one registered output.
  struct Id {
    std::size_t index;
  };

  OutputFiles() = default;
  /// Removes the temporary files of a set that was not committed (an exception is on its way).
  ~OutputFiles();
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;

  /// Registers the destination of `what` (how the user named it: "OUTPUT", "--removed"; used in messages): a path,
  /// or "-" for standard output. An empty path means the output was not asked for; write() then does nothing.
  /// Touches nothing on disk.
  Id add(const std::string& what, const std::string& path);

  bool requested(Id id) const { return !outputs_.at(id.index).path.empty(); }
  bool toStdout(Id id) const { return isStdStream(outputs_.at(id.index).path); }
  /// Whether any requested output is standard output.
  bool anyToStdout() const;

  /// Checks every destination before the work starts. Throws OutputConflictError when two outputs name the same
  /// file (the same inode, or the same normalised path for files still to be created) or more than one is standard
  /// output; OutputError when a destination cannot be written (missing directory, a directory, no permission).
  /// Creates nothing. write() calls it if the tool did not.
  void validate();

  /// Writes output `id` now: a file to its temporary next to the (link-resolved) target, a device or FIFO in place.
  /// "-" is streamed to standard output when every other output has been written already (write it last), and
  /// otherwise held in memory and written by commit(), before the renames: what reached stdout cannot be undone.
  /// Throws OutputError naming the user's path and the cause. Does nothing for an output that was not requested.
  void write(Id id, const Writer& writer);

  /// Writes a held standard output, then renames every temporary file onto its target, with the cleanup signals held
  /// off so that a signal never leaves some outputs renamed and others not. Every requested output must have been written.
  void commit();

 private:
  struct Output {
    std::string what;       // "OUTPUT", "--removed", ...
    std::string path;       // as the user gave it; "-" = stdout, "" = not requested
    std::string target;     // path with symbolic links followed: the file that is written
    std::string temporary;  // while written and not yet renamed
    int signal_slot = -1;   // its entry in the table the signal handler cleans
    bool in_place = false;  // a device, a FIFO or stdout: written directly
    bool written = false;
    bool stdout_held = false;  // stdout written before other outputs: held in memory until commit()
    std::string held_stdout;
  };

  void removeTemporaries() noexcept;

  std::vector<Output> outputs_;
  bool validated_ = false;
  bool committed_ = false;
};

/// Writes into `os` what `writer` writes to a file name (for PCL's writers that only take one, e.g.
/// pcl::io::saveVTKFile): the writer gets the name of an anonymous in-memory file, which leaves nothing on disk,
/// even when the process is killed. Throws OutputError if the copy cannot be made.
void writeThroughFileName(std::ostream& os, const std::function<void(const std::string& path)>& writer);

/// The cause of a failed system call in the words of a message: "no space left on device", "permission denied".
std::string describeErrno(int error);

/// Makes file descriptors 0, 1 and 2 valid before anything opens a file: a tool started with stdout closed
/// (`>&-`) would otherwise get its first output file as descriptor 1 and mix the JSON into it. A closed stdout or
/// stderr becomes /dev/null opened read-only (writes fail, so a closed stdout is reported, not silently ignored);
/// a closed stdin becomes /dev/null opened write-only (reads fail).
void reserveStandardDescriptors();

/// Flushes std::cout and checks it and C's stdout: throws OutputError("<stdout>: ...") if a write failed.
void checkStandardOutput();

}  // namespace io
}  // namespace pcl_haptic
