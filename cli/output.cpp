#include "output.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

namespace inshape::cli {

namespace {

// The temporary files in flight, for the signal handler (async-signal-safe: fixed buffers and
// unlink()). `export` has one per generated file open at once (all renamed only when all are
// complete); past kSlots the extra ones are not removed on a signal (none writes that many).
constexpr int kSlots = 16;
char g_temp_path[kSlots][PATH_MAX + 64];
volatile std::sig_atomic_t g_temp_active[kSlots] = {};

int claim_slot(const std::string& temp) {
  for (int i = 0; i < kSlots; ++i)
    if (!g_temp_active[i]) {
      std::memcpy(g_temp_path[i], temp.c_str(), temp.size() + 1);
      g_temp_active[i] = 1;
      return i;
    }
  return -1;
}

extern "C" void remove_temp_and_reraise(int sig) {
  for (int i = 0; i < kSlots; ++i)
    if (g_temp_active[i]) ::unlink(g_temp_path[i]);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

void install_cleanup_handlers() {
  static bool installed = false;
  if (installed) return;
  installed = true;
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) std::signal(sig, remove_temp_and_reraise);
}

std::string reason(int error) { return std::strerror(error); }

struct Resolved {
  bool in_place = false;
  int dup_fd = -1;         // /dev/fd/N: write to our descriptor N, as the shell opened it
  std::string target;      // the real path (regular file) after following symlinks
  bool exists = false;
  struct stat st {};
};

// Follows symlinks by hand (realpath() needs the final file to exist, and would not tell a /proc
// magic link such as /dev/fd/N -> "pipe:[123]" from a path).
Resolved resolve(const std::string& path, const std::string& what) {
  std::string p = path;
  for (int hop = 0; hop < 40; ++hop) {
    const std::size_t slash = p.rfind('/');
    const std::string dir = slash == std::string::npos ? "." : slash == 0 ? "/" : p.substr(0, slash);
    const std::string base = slash == std::string::npos ? p : p.substr(slash + 1);
    if (base.empty() || base == "." || base == "..")
      throw std::invalid_argument(fmt::format("{}: cannot write '{}': is a directory", what, path));
    char real[PATH_MAX];
    if (!::realpath(dir.c_str(), real))
      throw std::invalid_argument(fmt::format("{}: cannot write '{}': {}", what, path, reason(errno)));
    const std::string real_dir = real;
    const std::string full = (real_dir == "/" ? "" : real_dir) + "/" + base;
    Resolved r;
    if (real_dir == "/proc" || real_dir.rfind("/proc/", 0) == 0) {
      // /dev/fd/N, /dev/stdout, /proc/self/fd/N: a descriptor this process already has.
      r.in_place = true;
      const bool fd_dir = real_dir.size() > 3 && real_dir.compare(real_dir.size() - 3, 3, "/fd") == 0;
      char* end = nullptr;
      const long n = std::strtol(base.c_str(), &end, 10);
      if (fd_dir && end && *end == '\0' && n >= 0 && n < INT_MAX) r.dup_fd = static_cast<int>(n);
      return r;
    }
    if (::lstat(full.c_str(), &r.st) != 0) {
      if (errno != ENOENT) throw std::invalid_argument(fmt::format("{}: cannot write '{}': {}", what, path, reason(errno)));
      r.target = full;  // a new regular file
      return r;
    }
    if (S_ISLNK(r.st.st_mode)) {
      char link[PATH_MAX];
      const ssize_t n = ::readlink(full.c_str(), link, sizeof link - 1);
      if (n < 0) throw std::invalid_argument(fmt::format("{}: cannot write '{}': {}", what, path, reason(errno)));
      link[n] = '\0';
      p = link[0] == '/' ? std::string(link) : real_dir + "/" + link;
      continue;
    }
    if (S_ISDIR(r.st.st_mode))
      throw std::invalid_argument(fmt::format("{}: cannot write '{}': is a directory", what, path));
    r.exists = true;
    r.in_place = !S_ISREG(r.st.st_mode);
    r.target = full;
    return r;
  }
  throw std::invalid_argument(fmt::format("{}: cannot write '{}': too many levels of symbolic links", what, path));
}

}  // namespace

OutputFile::OutputFile(const std::string& path, std::string option) : option_(std::move(option)), path_(path) {
  buffer_.reserve(kBlock + 4096);
  const std::string what = option_;
  if (path == "-") {
    fd_ = STDOUT_FILENO;
    return;
  }
  if (path.empty()) throw std::invalid_argument(fmt::format("{}: the file name is empty", what));
  const Resolved r = resolve(path, what);
  if (r.in_place) {
    if (r.dup_fd >= 0) {
      fd_ = ::fcntl(r.dup_fd, F_DUPFD_CLOEXEC, 3);
    } else {
      // No O_TRUNC: a device or FIFO has nothing to truncate, and O_CREAT is not wanted either.
      fd_ = ::open(path.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY);
    }
    if (fd_ < 0) throw std::invalid_argument(fmt::format("{}: cannot write '{}': {}", what, path, reason(errno)));
    owned_ = true;
    return;
  }
  // A regular file: a temporary beside the real target, renamed over it at commit().
  target_ = r.target;
  // The rename would replace a file we may not write (a 0444 file in a writable directory), where
  // the shell's `>` says "Permission denied": ask the kernel whether the target itself is writable
  // by our effective ids, so root may (as with `>`) and a read-only file system says so.
  if (r.exists && ::faccessat(AT_FDCWD, target_.c_str(), W_OK, AT_EACCESS) != 0)
    throw std::invalid_argument(fmt::format("{}: cannot write '{}': {}", what, path, reason(errno)));
  const std::size_t slash = target_.rfind('/');
  std::string temp = target_.substr(0, slash + 1) + "." + target_.substr(slash + 1) + ".inshape-XXXXXX";
  if (temp.size() >= sizeof g_temp_path[0])
    throw std::invalid_argument(fmt::format("{}: cannot write '{}': path too long", what, path));
  install_cleanup_handlers();
  fd_ = ::mkostemp(temp.data(), O_CLOEXEC);
  if (fd_ < 0)
    throw std::invalid_argument(fmt::format("{}: cannot write '{}': cannot create a temporary file in '{}': {}", what,
                                            path, target_.substr(0, std::max<std::size_t>(slash, 1)), reason(errno)));
  owned_ = true;
  temp_ = temp;
  slot_ = claim_slot(temp);
  if (r.exists) {
    // Keep the replaced file's permissions and, where we may (root), its owner.
    ::fchmod(fd_, r.st.st_mode & 07777);
    if (::fchown(fd_, r.st.st_uid, r.st.st_gid) != 0) {
    }
  } else {
    const mode_t mask = ::umask(0);
    ::umask(mask);
    ::fchmod(fd_, 0666 & ~mask);  // what open(O_CREAT) would have made; mkstemp makes 0600
  }
}

OutputFile::~OutputFile() {
  // Written in place (stdout, a FIFO, a device) and not committed: an error is on its way. What was
  // produced before it goes out first (shape's rows before a bad input row, as README promises);
  // best effort, a second failure would only hide the first error.
  if (temp_.empty() && fd_ >= 0 && !buffer_.empty()) {
    const char* p = buffer_.data();
    std::size_t left = buffer_.size();
    while (left > 0) {
      const ssize_t n = ::write(fd_, p, left);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      p += n;
      left -= static_cast<std::size_t>(n);
    }
  }
  if (owned_ && fd_ >= 0) ::close(fd_);
  if (!temp_.empty()) {
    ::unlink(temp_.c_str());
    if (slot_ >= 0) g_temp_active[slot_] = 0;
  }
}

void OutputFile::write_failed(int error) {
  const std::string name = path_ == "-" ? "standard output" : fmt::format("'{}'", path_);
  throw std::runtime_error(option_.empty() ? fmt::format("cannot write {}: {}", name, reason(error))
                                           : fmt::format("{}: cannot write {}: {}", option_, name, reason(error)));
}

void OutputFile::flush() {
  const char* p = buffer_.data();
  std::size_t left = buffer_.size();
  while (left > 0) {
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int error = errno;
      buffer_.clear();  // the target refuses it: the destructor must not try these bytes again
      write_failed(error);
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  buffer_.clear();
}

void OutputFile::commit() {
  flush();
  if (!owned_) return;
  if (!temp_.empty() && ::fsync(fd_) != 0) write_failed(errno);
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) write_failed(errno);
  if (temp_.empty()) return;
  if (::rename(temp_.c_str(), target_.c_str()) != 0) {
    const int error = errno;
    throw std::runtime_error(fmt::format("{}: cannot replace '{}': {}", option_, target_, reason(error)));
  }
  if (slot_ >= 0) g_temp_active[slot_] = 0;
  slot_ = -1;
  temp_.clear();
}

void write_output(const std::string& path, const std::string& option, std::string_view text) {
  OutputFile out(path, option);
  out.write(text);
  out.commit();
}

}  // namespace inshape::cli
