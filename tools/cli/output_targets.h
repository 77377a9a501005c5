// Where a command's output goes (tools/cli/outputs.md): the path as the system resolves it, so
// that an output is never written over a symbolic link, never waits for ever on a FIFO and is
// checked before the command's work.
//   * A regular file (or a path still to be created) is written by replacing it: a temporary
//     file in its folder renamed over it (tools/cli/output_files.h). A symbolic link is followed
//     to the file it names, which is replaced; the link stays.
//   * A path that names an open file descriptor of this process (/dev/stdout, /dev/stderr,
//     /dev/fd/N, /proc/self/fd/N, or a link to one of them) is written through that descriptor;
//     any other target that is not a regular file (a device, a FIFO) is opened and written
//     through as a stream. Neither is ever renamed over.
//   * A FIFO is opened without waiting: one that no process reads is refused.
#pragma once

#include <string>
#include <vector>

namespace smacfit {

// A file a command reads or writes, with the command-line option or argument that names it
// ("--json", "CASE").
struct NamedPath {
  std::string option;
  std::string path;
};

struct OutputTarget {
  enum class Kind { File, Stream, Refused };
  Kind kind = Kind::Refused;
  // File: the regular file to replace or create, its folder's links resolved. Stream: the
  // path to open (its folder's links resolved), unless `descriptor` is set.
  std::string path;
  int descriptor = -1;  // Stream through this process's open descriptor N: N
  bool append = false;  // Stream through another process's descriptor: appended to
  std::string problem;  // Refused: why ("is a folder, not a file")
};

// Resolves `path` (its folder's links, then the links it is, at most 40 as the system allows),
// without opening anything.
OutputTarget resolve_output(const std::string& path);

// Opens a stream target for writing: a descriptor of its own (a duplicate of this process's,
// or the device or FIFO opened without waiting, then made blocking); -1 with `problem` set
// when it cannot be ("a FIFO that no process reads").
int open_output_stream(const OutputTarget& target, std::string* problem);

// The check of a command's outputs before its work: each output that cannot be written
// ("--json a: is a folder, not a file", "--json ff: a FIFO that no process reads"), one message
// a problem. The streams among them are opened and kept for OutputFiles::commit (a FIFO's
// reader waits for them), which takes each by its path (take_prepared_stream).
std::vector<std::string> prepare_outputs(const std::vector<NamedPath>& outputs);

// The descriptor prepare_outputs opened for `path`, handed over (the caller closes it); -1 when
// there is none.
int take_prepared_stream(const std::string& path);

}  // namespace smacfit
