#include "io/output_file.h"

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <unistd.h>
#include <utility>

#include "io/file_util.h"

namespace af::io {

namespace fs = std::filesystem;

namespace {

// Linux gives up after 40 links (ELOOP); so does the rule, with a message of its own.
constexpr int kMaxLinkHops = 40;

Error refused(const std::string& path, const std::string& why) {
  return makeError(ErrorCode::InvalidArgument, "cannot write '" + path + "': " + why);
}

}  // namespace

Result<std::string> outputTarget(const std::string& path) {
  if (path.empty()) return makeError(ErrorCode::InvalidArgument, "no output path given");
  fs::path target(path);
  std::error_code ec;
  for (int hop = 0;; ++hop) {
    const fs::file_status st = fs::symlink_status(target, ec);
    if (st.type() != fs::file_type::symlink) break;
    if (hop == kMaxLinkHops) return refused(path, "more than " + std::to_string(kMaxLinkHops) + " symbolic links to follow");
    const fs::path next = fs::read_symlink(target, ec);
    if (ec) return refused(path, "cannot read the symbolic link '" + target.string() + "': " + ec.message());
    target = next.is_absolute() ? next : target.parent_path() / next;
  }
  const std::string shown = target.string() == path ? "it" : "its link target '" + target.string() + "'";
  const fs::file_status st = fs::symlink_status(target, ec);
  if (st.type() == fs::file_type::not_found) {
    const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
    if (!isDirectory(folder.string()))
      return makeError(ErrorCode::IoError, "cannot write '" + path + "': folder '" + folder.string() + "' does not exist");
    return target.string();
  }
  if (st.type() == fs::file_type::regular) return target.string();
  if (ec) return makeError(ErrorCode::IoError, "cannot write '" + path + "': " + ec.message());
  return refused(path, shown + " is " + fileKindText(target.string()) +
                           ", not a regular file; an output never replaces one (choose a file name)");
}

Status checkOutputPath(const std::string& path) {
  AF_TRY(outputTarget(path));
  return {};
}

Result<OutputFile> OutputFile::begin(const std::string& path, TempName naming) {
  static std::atomic<unsigned> counter{0};
  AF_ASSIGN(const std::string target, outputTarget(path));
  const fs::path t(target);
  const std::string unique = std::to_string(::getpid()) + "-" + std::to_string(counter++);
  std::string name = ".";
  if (naming == TempName::Hidden) name.append(t.filename().string()).append(".tmp-").append(unique);
  else name.append("tmp-").append(unique).append("-").append(t.filename().string());
  OutputFile out;
  out.path_ = path;
  out.target_ = target;
  out.tempPath_ = (t.parent_path() / name).string();
  out.done_ = false;
  return out;
}

OutputFile::OutputFile(OutputFile&& other) noexcept
    : path_(std::move(other.path_)),
      target_(std::move(other.target_)),
      tempPath_(std::move(other.tempPath_)),
      done_(std::exchange(other.done_, true)) {}

OutputFile::~OutputFile() { discard(); }

void OutputFile::discard() {
  if (!done_) {
    std::error_code ec;
    fs::remove(tempPath_, ec);
  }
  done_ = true;
}

Status OutputFile::commit() {
  if (done_) return makeError(ErrorCode::InvalidArgument, "'" + path_ + "': commit after the write was finished");
  auto again = outputTarget(path_);
  if (!again.ok()) {
    discard();
    return again.error();
  }
  if (*again != target_) {
    discard();
    return makeError(ErrorCode::IoError, "cannot write '" + path_ + "': it changed while being written (now '" + *again +
                                             "'); nothing was replaced");
  }
  std::error_code ec;
  fs::rename(tempPath_, target_, ec);
  if (ec) {
    discard();
    return makeError(ErrorCode::IoError, "cannot move the written file to '" + path_ + "': " + ec.message());
  }
  done_ = true;
  return {};
}

Status writeFileAtomically(const std::string& path, std::string_view bytes) {
  AF_ASSIGN(OutputFile out, OutputFile::begin(path));
  std::FILE* f = std::fopen(out.tempPath().c_str(), "wb");
  if (!f) return makeError(ErrorCode::IoError, "cannot write '" + path + "': " + std::strerror(errno));
  const bool written = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  const int writeErrno = errno;
  if (std::fclose(f) != 0 || !written)
    return makeError(ErrorCode::IoError, "writing '" + path + "' failed: " + std::strerror(written ? errno : writeErrno));
  return out.commit();
}

}  // namespace af::io
