// Running a parser that may abort the process (an assert() in a system library) in a forked
// child, and talking to it over a pipe. POSIX only; used by the DICOM series reader, since
// Debian's GDCM is built with assertions on and a malformed file can abort() inside it, which
// no try/catch can stop.
//
// The child is a fork of the caller: it sees the caller's memory (copy-on-write), runs one
// function, writes its answer to the pipe and leaves with _exit (no atexit handlers, no flush of
// stdio buffers inherited from the parent). Only the forking thread exists in the child, so the
// function must not wait on locks other threads might have held (logging, thread pools): it
// should do pure parsing and send anything it wants logged back to the parent as a message.
//
// Wire format: each message is a 1-byte tag, a little-endian uint64 payload length and the
// payload. The parent decides what a well-formed answer is and validates every length before it
// allocates anything from it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

#include "core/result.h"

namespace af::io {

// The child's end of the pipe. write() returns false when the parent is gone.
class ChildChannel {
 public:
  explicit ChildChannel(int fd) : fd_(fd) {}
  bool send(char tag, const void* payload, uint64_t bytes);
  bool send(char tag, const std::string& payload) { return send(tag, payload.data(), payload.size()); }

 private:
  int fd_;
};

// How the child ended.
struct ChildExit {
  bool signaled = false;  // killed by a signal (abort(), SIGSEGV, our timeout's SIGKILL)
  int signal = 0;
  int exitCode = 0;       // when !signaled
  bool timedOut = false;  // the parent killed it after kChildSilenceLimitMs without a message
};

// A child may stay silent this long (between messages) before it is declared hung and killed.
constexpr int kChildSilenceLimitMs = 60000;

// Where framed messages are read from: the child's pipe, or bytes in memory (tests, fuzzing).
class MessageSource {
 public:
  virtual ~MessageSource() = default;
  // Reads the next message header. Returns false at a clean end of stream (nothing more between
  // messages); an error for a cut-off message or a failed read.
  virtual Result<bool> nextHeader(char& tag, uint64_t& bytes) = 0;
  // Reads exactly `bytes` payload bytes into dst (which the caller sized after validating).
  virtual Status readPayload(void* dst, uint64_t bytes) = 0;
};

// The parent's end: reads framed messages with a silence deadline.
class ChildProcess : public MessageSource {
 public:
  // Forks; the child runs body(channel) with the default disposition for the fatal signals
  // (so that abort() kills it rather than running an inherited crash handler) and exits 0.
  // memoryBudgetBytes > 0 caps the child's address space at what it inherited plus this much
  // (RLIMIT_AS), so that a parser believing a lying length field fails with bad_alloc at once
  // instead of allocating and zeroing gigabytes. Not applied in sanitizer builds, whose shadow
  // memory reservations make RLIMIT_AS meaningless.
  static Result<ChildProcess> start(const std::function<void(ChildChannel&)>& body, uint64_t memoryBudgetBytes = 0);
  ChildProcess(ChildProcess&& other) noexcept;
  ChildProcess& operator=(ChildProcess&&) = delete;
  ChildProcess(const ChildProcess&) = delete;
  ~ChildProcess() override;  // kills and reaps a child that was not finished

  // A silent child (kChildSilenceLimitMs) is an error too.
  Result<bool> nextHeader(char& tag, uint64_t& bytes) override;
  Status readPayload(void* dst, uint64_t bytes) override;
  // Discards the rest of the stream, kills the child if asked, and reaps it.
  ChildExit finish(bool kill);

 private:
  ChildProcess(int pid, int fd) : pid_(pid), fd_(fd) {}
  Status readExact(void* dst, uint64_t bytes, bool& cleanEof);
  int pid_ = -1;
  int fd_ = -1;
  bool timedOut_ = false;
};

}  // namespace af::io
