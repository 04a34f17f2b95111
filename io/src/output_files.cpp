#include "pcl_haptic/io/output_files.h"

#include <atomic>
#include <cctype>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <streambuf>
#include <fcntl.h>
#include <limits.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

namespace pcl_haptic {
namespace io {
namespace {

constexpr const char* kStdoutName = "<stdout>";

[[noreturn]] void fail(const std::string& name, const std::string& problem) {
  throw OutputError(name + ": " + problem);
}

// --- Temporary files removed on signals ------------------------------------------------------------------------
//
// The handler may only use async-signal-safe calls, so the paths live in a fixed table of plain character arrays,
// each published by an atomic flag once its path is complete. A tool has a handful of outputs: 16 slots are many;
// an output that finds no free slot (or a path too long for one) is still written, only not cleaned on a signal.

constexpr int kSignalSlots = 16;
constexpr std::size_t kSlotPathBytes = PATH_MAX;
constexpr int kCleanupSignals[] = {SIGINT, SIGTERM, SIGHUP, SIGPIPE};

struct SignalSlot {
  std::atomic<bool> used{false};
  char path[kSlotPathBytes];
};
SignalSlot g_slots[kSignalSlots];
std::mutex g_slots_mutex;  // claiming a slot (never taken in the handler)

extern "C" void removeTemporariesAndDie(int sig) {
  for (auto& slot : g_slots)
    if (slot.used.load(std::memory_order_acquire)) ::unlink(slot.path);
  // Die of the same signal, as if we had not caught it: the shell and `set -o pipefail` see what happened.
  struct sigaction default_action {};
  default_action.sa_handler = SIG_DFL;
  sigemptyset(&default_action.sa_mask);
  ::sigaction(sig, &default_action, nullptr);
  ::raise(sig);  // blocked until the handler returns, then delivered with the default action
}

void installCleanupHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (const int sig : kCleanupSignals) {
      struct sigaction current {};
      if (::sigaction(sig, nullptr, &current) != 0) continue;
      // A signal the caller ignores (nohup, a background job's SIGINT) or handles itself is left alone.
      if ((current.sa_flags & SA_SIGINFO) || current.sa_handler != SIG_DFL) continue;
      struct sigaction action {};
      action.sa_handler = removeTemporariesAndDie;
      sigemptyset(&action.sa_mask);
      for (const int other : kCleanupSignals) sigaddset(&action.sa_mask, other);
      ::sigaction(sig, &action, nullptr);
    }
  });
}

int claimSignalSlot(const std::string& path) {
  if (path.size() >= kSlotPathBytes) return -1;
  installCleanupHandlers();
  std::lock_guard<std::mutex> lock(g_slots_mutex);
  for (int i = 0; i < kSignalSlots; ++i) {
    if (g_slots[i].used.load(std::memory_order_relaxed)) continue;
    std::memcpy(g_slots[i].path, path.c_str(), path.size() + 1);
    g_slots[i].used.store(true, std::memory_order_release);
    return i;
  }
  return -1;
}

void releaseSignalSlot(int slot) {
  if (slot >= 0) g_slots[slot].used.store(false, std::memory_order_release);
}

/// Holds the cleanup signals off for its lifetime (the renames of a commit).
class SignalBlock {
 public:
  SignalBlock() {
    sigset_t set;
    sigemptyset(&set);
    for (const int sig : kCleanupSignals) sigaddset(&set, sig);
    ::pthread_sigmask(SIG_BLOCK, &set, &previous_);
  }
  ~SignalBlock() { ::pthread_sigmask(SIG_SETMASK, &previous_, nullptr); }
  SignalBlock(const SignalBlock&) = delete;
  SignalBlock& operator=(const SignalBlock&) = delete;

 private:
  sigset_t previous_;
};

// --- Writing to a file descriptor with the cause of a failure kept ----------------------------------------------

/// A std::streambuf on a file descriptor that remembers errno of the first failed write (std::ofstream only says
/// that something failed, and PCL's writers turn that into "could not encode").
class DescriptorBuffer : public std::streambuf {
 public:
  explicit DescriptorBuffer(int fd) : fd_(fd), buffer_(kBufferBytes) { resetPut(); }
  int error() const { return error_; }

 protected:
  int_type overflow(int_type ch) override {
    if (!flushBuffer()) return traits_type::eof();
    if (!traits_type::eq_int_type(ch, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(ch);
      pbump(1);
    }
    return traits_type::not_eof(ch);
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    if (n < static_cast<std::streamsize>(buffer_.size())) return std::streambuf::xsputn(s, n);
    // A large block (a binary body) goes straight out instead of through the buffer.
    if (!flushBuffer() || !writeAll(s, static_cast<std::size_t>(n))) return 0;
    return n;
  }
  int sync() override { return flushBuffer() ? 0 : -1; }

 private:
  static constexpr std::size_t kBufferBytes = std::size_t{1} << 16;

  void resetPut() { setp(buffer_.data(), buffer_.data() + buffer_.size()); }
  bool flushBuffer() {
    const bool ok = writeAll(pbase(), static_cast<std::size_t>(pptr() - pbase()));
    resetPut();
    return ok;
  }
  bool writeAll(const char* data, std::size_t size) {
    if (error_ != 0) return false;
    while (size > 0) {
      const ssize_t n = ::write(fd_, data, size);
      if (n < 0) {
        if (errno == EINTR) continue;
        error_ = errno;
        return false;
      }
      data += n;
      size -= static_cast<std::size_t>(n);
    }
    return true;
  }

  int fd_;
  std::vector<char> buffer_;
  int error_ = 0;
};

std::string writeProblem(const std::string& name, int error) {
  if (name == kStdoutName && error == EBADF) return "standard output is closed";
  return "cannot write: " + describeErrno(error);
}

/// Runs `writer` on a stream to `fd`. A writer that fails because the descriptor failed (a full disk makes PCL
/// report "could not encode") is reported with the descriptor's cause.
void writeToDescriptor(int fd, const std::string& name, const OutputFiles::Writer& writer) {
  DescriptorBuffer buffer(fd);
  std::ostream os(&buffer);
  try {
    writer(os);
    os.flush();
  } catch (const std::exception&) {
    if (buffer.error() != 0) fail(name, writeProblem(name, buffer.error()));
    throw;
  }
  if (buffer.error() != 0) fail(name, writeProblem(name, buffer.error()));
  if (!os) fail(name, "write failed");
}

// --- Paths -----------------------------------------------------------------------------------------------------

std::string directoryOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

std::string baseNameOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

/// `path` with its symbolic links followed to the file they finally name (which may not exist yet).
std::string followLinks(const std::string& path) {
  constexpr int kMaxHops = 40;  // Linux's own limit (ELOOP)
  std::string current = path;
  for (int hop = 0; hop < kMaxHops; ++hop) {
    struct stat info;
    if (::lstat(current.c_str(), &info) != 0 || !S_ISLNK(info.st_mode)) return current;
    std::vector<char> link(PATH_MAX);
    const ssize_t n = ::readlink(current.c_str(), link.data(), link.size());
    if (n <= 0 || static_cast<std::size_t>(n) >= link.size()) return current;
    const std::string target(link.data(), static_cast<std::size_t>(n));
    current = target[0] == '/' ? target : directoryOf(current) + "/" + target;
  }
  return current;  // a loop: stat() reports ELOOP
}

/// What two outputs are compared by: the inode of an existing file, else the normalised absolute path.
struct Identity {
  bool comparable = true;  // character devices (/dev/null, a terminal) may well receive several outputs
  bool by_inode = false;
  dev_t device = 0;
  ino_t inode = 0;
  std::string path;
  bool operator==(const Identity& other) const {
    if (!comparable || !other.comparable || by_inode != other.by_inode) return false;
    return by_inode ? device == other.device && inode == other.inode : path == other.path;
  }
};

// An existing file is compared by its inode; a character device (/dev/null, a terminal) is never "the same file".
Identity identityOfFile(const struct stat& info) {
  Identity id;
  if (S_ISCHR(info.st_mode)) {
    id.comparable = false;
    return id;
  }
  id.by_inode = true;
  id.device = info.st_dev;
  id.inode = info.st_ino;
  return id;
}

Identity identityOfDescriptor(int fd) {
  struct stat info;
  if (::fstat(fd, &info) != 0) {
    Identity id;
    id.comparable = false;
    return id;
  }
  return identityOfFile(info);
}

Identity identityOfPath(const std::string& path) {
  const std::string target = followLinks(path);
  struct stat info;
  if (::stat(target.c_str(), &info) == 0) return identityOfFile(info);
  Identity id;
  // Not there yet: the real path of its directory (which resolves links and "..") plus the name.
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::path directory = fs::canonical(directoryOf(target), error);
  id.path = error ? fs::absolute(target, error).lexically_normal().string()
                  : (directory / baseNameOf(target)).string();
  return id;
}

}  // namespace

std::string describeErrno(int error) {
  std::string text = std::strerror(error);
  if (!text.empty()) text[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(text[0])));
  return text;
}

// --- OutputFiles -----------------------------------------------------------------------------------------------

OutputFiles::~OutputFiles() {
  if (!committed_) removeTemporaries();
}

OutputFiles::Id OutputFiles::add(const std::string& what, const std::string& path) {
  if (validated_) throw std::logic_error("OutputFiles::add after validate");
  Output output;
  output.what = what;
  output.path = path;
  outputs_.push_back(output);
  return Id{outputs_.size() - 1};
}

bool OutputFiles::anyToStdout() const {
  for (const auto& o : outputs_)
    if (isStdStream(o.path)) return true;
  return false;
}

void OutputFiles::validate() {
  if (validated_) return;
  // Contradictions first: they are usage errors, whatever the file system says.
  std::vector<const Output*> requested;
  std::vector<Identity> identities;
  const Output* on_stdout = nullptr;
  for (const auto& o : outputs_) {
    if (o.path.empty()) continue;
    if (isStdStream(o.path)) {
      if (on_stdout)
        throw OutputConflictError(on_stdout->what + " and " + o.what + ": only one output can be standard output (-)");
      on_stdout = &o;
    }
    requested.push_back(&o);
    identities.push_back(isStdStream(o.path) ? identityOfDescriptor(STDOUT_FILENO) : identityOfPath(o.path));
  }
  for (std::size_t i = 0; i < requested.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (identities[i] == identities[j]) {
        const auto name = [](const Output* o) {
          return isStdStream(o->path) ? std::string(kStdoutName) : "'" + o->path + "'";
        };
        const std::string names = requested[j]->path == requested[i]->path
                                      ? name(requested[i])
                                      : name(requested[j]) + " and " + name(requested[i]) + " are one file";
        throw OutputConflictError(requested[j]->what + " and " + requested[i]->what + " name the same file: " + names);
      }

  // Then whether each file can be written, so that the work is not done for nothing.
  for (auto& o : outputs_) {
    if (o.path.empty() || isStdStream(o.path)) continue;
    if (o.path.back() == '/') fail(o.path, "is a directory name, not a file name");
    o.target = followLinks(o.path);
    struct stat info;
    if (::stat(o.target.c_str(), &info) == 0) {
      if (S_ISDIR(info.st_mode)) fail(o.path, "is a directory");
      if (::access(o.target.c_str(), W_OK) != 0) fail(o.path, describeErrno(errno));
      if (!S_ISREG(info.st_mode)) {  // a device or FIFO: renaming onto it would replace the node itself
        o.in_place = true;
        continue;
      }
    } else if (errno != ENOENT) {
      fail(o.path, describeErrno(errno));  // a path component that is not a directory, no search permission, ...
    }
    const std::string directory = directoryOf(o.target);
    if (::stat(directory.c_str(), &info) != 0)
      fail(o.path, errno == ENOENT ? "no such directory '" + directory + "'" : describeErrno(errno));
    if (!S_ISDIR(info.st_mode)) fail(o.path, "'" + directory + "' is not a directory");
    if (::access(directory.c_str(), W_OK | X_OK) != 0)
      fail(o.path, describeErrno(errno) + " (cannot create files in '" + directory + "')");
  }
  validated_ = true;
}

void OutputFiles::write(Id id, const Writer& writer) {
  Output& o = outputs_.at(id.index);
  if (o.path.empty()) return;
  validate();
  if (o.written || !o.temporary.empty()) throw std::logic_error("OutputFiles: " + o.what + " written twice");
  if (isStdStream(o.path)) {
    bool last = true;
    for (const auto& other : outputs_) last = last && (&other == &o || other.path.empty() || other.written);
    if (last) {  // the usual case: streamed, nothing held in memory
      std::cout.flush();  // anything already in std::cout's buffer goes first
      writeToDescriptor(STDOUT_FILENO, kStdoutName, writer);
    } else {  // held until commit(): what reached stdout cannot be taken back if a later output fails
      std::ostringstream held;
      writer(held);
      if (!held) fail(kStdoutName, "write failed");
      o.held_stdout = held.str();
      o.stdout_held = true;
    }
    o.written = true;
    return;
  }
  if (o.in_place) {
    const int fd = ::open(o.target.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY);
    if (fd < 0) fail(o.path, "cannot open: " + describeErrno(errno));
    try {
      writeToDescriptor(fd, o.path, writer);
    } catch (...) {
      ::close(fd);
      throw;
    }
    if (::close(fd) != 0) fail(o.path, writeProblem(o.path, errno));
    o.written = true;
    return;
  }

  // A hidden name next to the target (same file system, so the rename is atomic), unique per process and output.
  static std::atomic<unsigned> counter{0};
  constexpr std::size_t kMaxBaseInName = 200;  // keeps the temporary name under NAME_MAX (255)
  const std::string base = baseNameOf(o.target).substr(0, kMaxBaseInName);
  const std::string prefix = directoryOf(o.target) + "/." + base + "." + std::to_string(::getpid()) + ".";
  int fd = -1;
  for (int attempt = 0; fd < 0; ++attempt) {
    o.temporary = prefix + std::to_string(counter++) + ".tmp";
    o.signal_slot = claimSignalSlot(o.temporary);  // before the file exists: a signal in between finds nothing
    fd = ::open(o.temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) break;
    const int error = errno;
    releaseSignalSlot(o.signal_slot);
    o.signal_slot = -1;
    o.temporary.clear();
    if (error != EEXIST || attempt > 100)
      fail(o.path, "cannot create a file in '" + directoryOf(o.target) + "': " + describeErrno(error));
  }
  // A file that is replaced keeps its permissions, as if it had been written in place.
  struct stat info;
  if (::stat(o.target.c_str(), &info) == 0 && S_ISREG(info.st_mode)) ::fchmod(fd, info.st_mode & 07777);
  try {
    writeToDescriptor(fd, o.path, writer);
  } catch (...) {
    ::close(fd);
    throw;  // the destructor removes the temporary
  }
  if (::close(fd) != 0) fail(o.path, writeProblem(o.path, errno));
  o.written = true;
}

void OutputFiles::commit() {
  for (const auto& o : outputs_)
    if (!o.path.empty() && !o.written) throw std::logic_error("OutputFiles: " + o.what + " was never written");
  for (auto& o : outputs_) {
    if (!o.stdout_held) continue;
    std::cout.flush();
    writeToDescriptor(STDOUT_FILENO, kStdoutName, [&](std::ostream& os) { os << o.held_stdout; });
    o.stdout_held = false;
    std::string().swap(o.held_stdout);
  }
  {
    SignalBlock hold;
    for (auto& o : outputs_) {
      if (o.temporary.empty()) continue;
      if (std::rename(o.temporary.c_str(), o.target.c_str()) != 0)
        fail(o.path, "cannot write: " + describeErrno(errno));  // the rest are removed by the destructor
      releaseSignalSlot(o.signal_slot);
      o.signal_slot = -1;
      o.temporary.clear();
    }
  }
  committed_ = true;
}

void OutputFiles::removeTemporaries() noexcept {
  for (auto& o : outputs_) {
    if (!o.temporary.empty()) ::unlink(o.temporary.c_str());
    releaseSignalSlot(o.signal_slot);
    o.signal_slot = -1;
    o.temporary.clear();
  }
}

// --- Helpers ---------------------------------------------------------------------------------------------------

void writeThroughFileName(std::ostream& os, const std::function<void(const std::string& path)>& writer) {
  const int fd = ::memfd_create("pcl_haptic_output", MFD_CLOEXEC);
  if (fd < 0) throw OutputError("cannot create an in-memory file: " + describeErrno(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  writer("/proc/self/fd/" + std::to_string(fd));  // opens the same in-memory file by name
  if (::lseek(fd, 0, SEEK_SET) != 0) throw OutputError("cannot read the in-memory file: " + describeErrno(errno));
  std::vector<char> chunk(std::size_t{1} << 16);
  for (;;) {
    const ssize_t n = ::read(fd, chunk.data(), chunk.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw OutputError("cannot read the in-memory file: " + describeErrno(errno));
    if (n == 0) break;
    os.write(chunk.data(), n);
    if (!os) return;  // the caller's stream knows why
  }
}

void reserveStandardDescriptors() {
  for (int fd = STDIN_FILENO; fd <= STDERR_FILENO; ++fd) {
    if (::fcntl(fd, F_GETFD) != -1 || errno != EBADF) continue;
    // The lowest free descriptor is `fd` itself, the lower ones being open by now.
    const int opened = ::open("/dev/null", fd == STDIN_FILENO ? O_WRONLY : O_RDONLY);
    if (opened >= 0 && opened != fd) ::close(opened);
  }
}

void checkStandardOutput() {
  std::cout.flush();
  errno = 0;
  const bool failed = std::fflush(stdout) != 0 || std::ferror(stdout) || !std::cout;
  if (failed) fail(kStdoutName, writeProblem(kStdoutName, errno != 0 ? errno : EIO));
}

}  // namespace io
}  // namespace pcl_haptic
