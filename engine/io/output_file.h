// Output files: the one rule every writer of the engine follows for the path it is given, and
// the temporary-file-plus-rename cycle that makes a failed write leave nothing that looks valid.
//
// The rule (outputTarget), so that `--out /dev/null` run as root, a FIFO, a folder or a socket
// is never replaced by a regular file:
// - nothing at the path: the file is created (its folder must exist);
// - a regular file: it is replaced atomically (temporary beside it, then rename);
// - a symbolic link: written through. The link stays a link; its final target (links followed,
//   at most 40 of them) is what the rename replaces or creates, so the temporary goes beside the
//   target, on its file system. This is what `>` does in a shell, and a link into a results
//   folder keeps working; the rule below then applies to the target;
// - anything else (directory, FIFO, character or block device, socket): refused with an
//   InvalidArgument naming the path and what is there. Writing through a device or a FIFO
//   would need an open that can block or a write without the rename, so it is not offered.
// The check runs when a write begins and again just before the rename; what changes in between
// (another process swapping the file) is not guarded against beyond that.
#pragma once

#include <string>
#include <string_view>

#include "core/result.h"

namespace af::io {

// The path a write of `path` renames onto (the link's target for a symbolic link), or the
// refusal described above.
Result<std::string> outputTarget(const std::string& path);
// The same rule for commands that refuse a bad output before their long work starts.
Status checkOutputPath(const std::string& path);

class OutputFile {
 public:
  // Hidden: ".NAME.tmp-PID-N", an extension no reader dispatches on, so a leftover of a crash is
  // never taken for data. KeepExtension: ".tmp-PID-N-NAME" for encoders that choose the format
  // from the extension (OpenCV). Both start with '.', which the folder readers skip.
  enum class TempName { Hidden, KeepExtension };

  static Result<OutputFile> begin(const std::string& path, TempName naming = TempName::Hidden);
  OutputFile(OutputFile&& other) noexcept;
  OutputFile& operator=(OutputFile&&) = delete;
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  ~OutputFile();  // removes the temporary unless committed

  const std::string& path() const { return path_; }          // as given, for messages
  const std::string& tempPath() const { return tempPath_; }  // where the writer puts the bytes
  // Renames the temporary onto the target after checking the rule again; on any failure the
  // temporary is removed and nothing at the path changes.
  Status commit();
  void discard();

 private:
  OutputFile() = default;
  std::string path_, target_, tempPath_;
  bool done_ = true;
};

// The whole cycle for writers that hold their bytes in memory (JSON, meshes, CSV).
Status writeFileAtomically(const std::string& path, std::string_view bytes);

}  // namespace af::io
