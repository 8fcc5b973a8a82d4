#include "io/subprocess.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <utility>

namespace af::io {

namespace {

// Ends the child at once. The raw exit_group skips what _exit would still run under the
// sanitizers (LeakSanitizer intercepts _exit and scans the whole copied heap: about a second
// per child, and reports of the parent's live objects as the child's leaks).
[[noreturn]] void leaveChild(int code) {
  ::syscall(SYS_exit_group, code);
  ::_exit(code);
}

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

// Virtual size of this process (first field of /proc/self/statm, in pages); 0 if unknown. Raw
// syscalls only: this runs in the child right after fork.
uint64_t currentAddressSpaceBytes() {
  const int fd = ::open("/proc/self/statm", O_RDONLY | O_CLOEXEC);
  if (fd < 0) return 0;
  char buf[64] = {};
  const ssize_t n = ::read(fd, buf, sizeof buf - 1);
  ::close(fd);
  if (n <= 0) return 0;
  uint64_t pages = 0;
  for (ssize_t i = 0; i < n && buf[i] >= '0' && buf[i] <= '9'; ++i) pages = pages * 10 + uint64_t(buf[i] - '0');
  return pages * uint64_t(::sysconf(_SC_PAGESIZE));
}

bool writeAll(int fd, const void* data, size_t bytes) {
  const char* p = static_cast<const char*>(data);
  while (bytes > 0) {
    const ssize_t n = ::write(fd, p, bytes);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    bytes -= size_t(n);
  }
  return true;
}

}  // namespace

bool ChildChannel::send(char tag, const void* payload, uint64_t bytes) {
  unsigned char header[9];
  header[0] = static_cast<unsigned char>(tag);
  for (int i = 0; i < 8; ++i) header[1 + i] = static_cast<unsigned char>(bytes >> (8 * i));
  return writeAll(fd_, header, sizeof header) && writeAll(fd_, payload, size_t(bytes));
}

Result<ChildProcess> ChildProcess::start(const std::function<void(ChildChannel&)>& body, uint64_t memoryBudgetBytes) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0)
    return makeError(ErrorCode::IoError, std::string("cannot create a pipe for the parser process: ") + std::strerror(errno));
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int e = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    return makeError(ErrorCode::IoError, std::string("cannot fork the parser process: ") + std::strerror(e));
  }
  if (pid == 0) {
    // Child. Inherited crash handlers (the application's, libFuzzer's) must not run for a
    // parser abort: the parent reports it. A closed parent end must end the child quietly.
    for (int sig : {SIGABRT, SIGSEGV, SIGBUS, SIGILL, SIGFPE, SIGPIPE}) ::signal(sig, SIG_DFL);
    // No core dump of an aborted parse: it is slow, expected, and would hold patient data.
    const rlimit noCore{0, 0};
    ::setrlimit(RLIMIT_CORE, &noCore);
    if (memoryBudgetBytes > 0 && !kSanitized) {
      if (const uint64_t current = currentAddressSpaceBytes(); current > 0) {
        const rlimit as{rlim_t(current + memoryBudgetBytes), rlim_t(current + memoryBudgetBytes)};
        ::setrlimit(RLIMIT_AS, &as);
      }
    }
    ::close(fds[0]);
    {
      ChildChannel channel(fds[1]);
      try {
        body(channel);
      } catch (...) {
        leaveChild(3);  // body is expected to catch; the parent reports a missing answer
      }
    }
    leaveChild(0);
  }
  ::close(fds[1]);
  return ChildProcess(int(pid), fds[0]);
}

ChildProcess::ChildProcess(ChildProcess&& other) noexcept
    : pid_(std::exchange(other.pid_, -1)), fd_(std::exchange(other.fd_, -1)), timedOut_(other.timedOut_) {}

ChildProcess::~ChildProcess() {
  if (pid_ > 0 || fd_ >= 0) finish(true);
}

Status ChildProcess::readExact(void* dst, uint64_t bytes, bool& cleanEof) {
  cleanEof = false;
  char* p = static_cast<char*>(dst);
  const uint64_t wanted = bytes;
  auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(kChildSilenceLimitMs);
  while (bytes > 0) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      timedOut_ = true;
      return makeError(ErrorCode::InvalidFile, "parser process silent for " + std::to_string(kChildSilenceLimitMs / 1000) + " s");
    }
    pollfd pfd{fd_, POLLIN, 0};
    const int r = ::poll(&pfd, 1, int(left.count()));
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) return makeError(ErrorCode::IoError, std::string("poll on the parser pipe: ") + std::strerror(errno));
    if (r == 0) continue;  // the deadline check above ends it
    const size_t chunk = size_t(std::min<uint64_t>(bytes, uint64_t(1) << 20));
    const ssize_t n = ::read(fd_, p, chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return makeError(ErrorCode::IoError, std::string("read from the parser pipe: ") + std::strerror(errno));
    if (n == 0) {
      cleanEof = bytes == wanted;
      return makeError(ErrorCode::InvalidFile, "parser process ended mid-message");
    }
    p += n;
    bytes -= uint64_t(n);
    deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(kChildSilenceLimitMs);
  }
  return {};
}

Result<bool> ChildProcess::nextHeader(char& tag, uint64_t& bytes) {
  unsigned char header[9];
  bool cleanEof = false;
  Status s = readExact(header, sizeof header, cleanEof);
  if (!s.ok()) {
    if (cleanEof) return false;
    return s.error();
  }
  tag = char(header[0]);
  bytes = 0;
  for (int i = 0; i < 8; ++i) bytes |= uint64_t(header[1 + i]) << (8 * i);
  return true;
}

Status ChildProcess::readPayload(void* dst, uint64_t bytes) {
  bool cleanEof = false;
  return readExact(dst, bytes, cleanEof);
}

ChildExit ChildProcess::finish(bool kill) {
  ChildExit exit;
  if (fd_ >= 0) ::close(std::exchange(fd_, -1));
  if (pid_ > 0) {
    if (kill || timedOut_) ::kill(pid_, SIGKILL);
    int status = 0;
    pid_t r;
    do r = ::waitpid(pid_, &status, 0);
    while (r < 0 && errno == EINTR);
    pid_ = -1;
    if (r > 0 && WIFSIGNALED(status)) {
      exit.signaled = true;
      exit.signal = WTERMSIG(status);
    } else if (r > 0 && WIFEXITED(status)) {
      exit.exitCode = WEXITSTATUS(status);
    } else {
      exit.exitCode = -1;
    }
  }
  exit.timedOut = timedOut_;
  return exit;
}

}  // namespace af::io
