#include "roughride/io/atomic_file.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <limits.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <cstdio>
#include <stdexcept>

#include "roughride/error.hpp"

namespace roughride {
namespace {

// ---- Registry of live temporaries, readable from a signal handler ----------
// Fixed storage (no allocation in the handler); a slot is claimed by a CAS on
// its state, filled, then published as live.
constexpr int kSlots = 64;
constexpr int kSlotPath = PATH_MAX;
enum : int { kFree = 0, kBusy = 1, kLive = 2 };
std::atomic<int> g_state[kSlots];
char g_path[kSlots][kSlotPath];

// Every signal whose default action ends the process: a temporary must not
// outlive any of them (SIGPIPE from a closed reader, SIGXFSZ from a file
// size limit, SIGQUIT, the user signals and the timers included).
constexpr int kCleanupSignals[] = {SIGINT,  SIGTERM, SIGHUP,  SIGQUIT,   SIGPIPE, SIGXFSZ,
                                   SIGXCPU, SIGUSR1, SIGUSR2, SIGALRM, SIGVTALRM, SIGPROF};

void on_signal(int sig) {
  for (int i = 0; i < kSlots; ++i)
    if (g_state[i].load() == kLive) ::unlink(g_path[i]);
  // Re-raise with the default action, so the exit status says "killed by".
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  ::sigaction(sig, &dfl, nullptr);
  ::raise(sig);
}

void install_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (int sig : kCleanupSignals) {
      struct sigaction old {};
      if (::sigaction(sig, nullptr, &old) != 0) continue;
      // Respect a program that ignores the signal or handles it itself.
      if (old.sa_handler != SIG_DFL || (old.sa_flags & SA_SIGINFO)) continue;
      struct sigaction sa {};
      sa.sa_handler = on_signal;
      sigemptyset(&sa.sa_mask);
      sa.sa_flags = SA_RESETHAND;
      ::sigaction(sig, &sa, nullptr);
    }
  });
}

int register_temp(const std::string& path) {
  if (path.size() >= std::size_t(kSlotPath)) return -1;
  install_handlers();
  for (int i = 0; i < kSlots; ++i) {
    int expected = kFree;
    if (g_state[i].compare_exchange_strong(expected, kBusy)) {
      std::memcpy(g_path[i], path.c_str(), path.size() + 1);
      g_state[i].store(kLive);
      return i;
    }
  }
  return -1;  // more than kSlots outputs at once: no signal cleanup for this one
}

void unregister_temp(int slot) {
  if (slot >= 0) g_state[slot].store(kFree);
}

std::string errno_text(int e) { return std::strerror(e); }

// Follows symbolic links to the file that is finally written (which may not
// exist yet: a dangling link creates its target).
std::string follow_links(const std::string& path) {
  namespace fs = std::filesystem;
  fs::path p(path);
  for (int hops = 0; hops < 40; ++hops) {
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return p.string();
    std::error_code ec;
    const fs::path to = fs::read_symlink(p, ec);
    if (ec) throw InputError(path, 0, "", "cannot read the symbolic link: " + ec.message());
    p = to.is_absolute() ? to : p.parent_path() / to;
  }
  throw InputError(path, 0, "", "too many levels of symbolic links");
}

mode_t current_umask() {
  // Linux shows the mask in /proc/self/status (since 4.7) without changing
  // it, so a program that changes its umask later (Python's os.umask) is
  // followed. Elsewhere umask() can only be read by setting it: done once,
  // before any thread of ours writes files.
  if (std::FILE* f = std::fopen("/proc/self/status", "r")) {
    char line[256];
    unsigned mask = 0;
    bool found = false;
    while (!found && std::fgets(line, sizeof line, f)) found = std::sscanf(line, "Umask: %o", &mask) == 1;
    std::fclose(f);
    if (found) return mode_t(mask);
  }
  static const mode_t mask = [] {
    const mode_t m = ::umask(022);
    ::umask(m);
    return m;
  }();
  return mask;
}

}  // namespace

namespace detail {

FdStreambuf::FdStreambuf() : buf_(1 << 16) { setp(buf_.data(), buf_.data() + buf_.size()); }

bool FdStreambuf::write_all(const char* p, std::size_t n) {
  while (n > 0 && !failed_) {
    const ssize_t w = ::write(fd_, p, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      failed_ = true;
      break;
    }
    p += w;
    n -= std::size_t(w);
  }
  return !failed_;
}

int FdStreambuf::sync() {
  const std::size_t n = std::size_t(pptr() - pbase());
  const bool ok = fd_ >= 0 && write_all(pbase(), n);
  setp(buf_.data(), buf_.data() + buf_.size());
  return ok ? 0 : -1;
}

FdStreambuf::int_type FdStreambuf::overflow(int_type ch) {
  if (sync() != 0) return traits_type::eof();
  if (!traits_type::eq_int_type(ch, traits_type::eof())) {
    *pptr() = traits_type::to_char_type(ch);
    pbump(1);
  }
  return traits_type::not_eof(ch);
}

std::streamsize FdStreambuf::xsputn(const char* s, std::streamsize n) {
  if (n <= epptr() - pptr()) {
    std::memcpy(pptr(), s, std::size_t(n));
    pbump(int(n));
    return n;
  }
  if (sync() != 0) return 0;
  if (std::size_t(n) >= buf_.size()) return write_all(s, std::size_t(n)) ? n : 0;
  std::memcpy(pptr(), s, std::size_t(n));
  pbump(int(n));
  return n;
}

}  // namespace detail

AtomicOutputFile::AtomicOutputFile(std::string path) : path_(std::move(path)), out_(&buf_) {
  if (path_.empty()) throw InputError("", 0, "-o", "empty output file name");
  if (path_ == "-") {
    fd_ = STDOUT_FILENO;
    buf_.attach(fd_);
    return;
  }
  // What the name finally refers to (stat follows symbolic links).
  struct stat st {};
  bool exists = ::stat(path_.c_str(), &st) == 0;
  if (exists && S_ISDIR(st.st_mode)) throw InputError(path_, 0, "-o", "is a directory, not an output file");
  // /dev/stdout, /proc/self/fd/N and the like name an open stream even when
  // it is a regular file: write through, never replace what they point at.
  const bool stream_alias = path_.rfind("/dev/", 0) == 0 || path_.rfind("/proc/", 0) == 0;
  if (exists && (!S_ISREG(st.st_mode) || stream_alias)) {
    // FIFO, character device, socket...: write straight through.
    fd_ = ::open(path_.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY);
    if (fd_ < 0) throw InputError(path_, 0, "", "cannot open output for writing: " + errno_text(errno));
    owns_fd_ = true;
    buf_.attach(fd_);
    return;
  }
  target_ = follow_links(path_);
  exists = ::stat(target_.c_str(), &st) == 0;
  // Regular file or a new one: an exclusive temporary beside it.
  const std::filesystem::path t(target_);
  const std::string dir = t.has_parent_path() ? t.parent_path().string() : ".";
  std::string name = dir + "/." + t.filename().string() + ".tmpXXXXXX";
  std::vector<char> tmpl(name.begin(), name.end());
  tmpl.push_back('\0');
  // No cleanup signal between creating the temporary and registering it:
  // one arriving in between would leave the file behind.
  install_handlers();
  sigset_t block, old_mask;
  sigemptyset(&block);
  for (int sig : kCleanupSignals) sigaddset(&block, sig);
  ::pthread_sigmask(SIG_BLOCK, &block, &old_mask);
  fd_ = ::mkostemp(tmpl.data(), O_CLOEXEC);
  if (fd_ < 0 && errno == ENAMETOOLONG) {
    name = dir + "/.roughride.tmpXXXXXX";
    tmpl.assign(name.begin(), name.end());
    tmpl.push_back('\0');
    fd_ = ::mkostemp(tmpl.data(), O_CLOEXEC);
  }
  if (fd_ < 0) {
    const int e = errno;
    ::pthread_sigmask(SIG_SETMASK, &old_mask, nullptr);
    throw InputError(path_, 0, "", "cannot create a temporary file in " + dir + ": " + errno_text(e));
  }
  owns_fd_ = true;
  temp_path_ = tmpl.data();
  slot_ = register_temp(temp_path_);
  ::pthread_sigmask(SIG_SETMASK, &old_mask, nullptr);
  // The permission bits the target has (or a new file would get).
  // Permission bits only: a data file written by roughride is never made
  // setuid, setgid or sticky, whatever the file it replaces was.
  const mode_t mode = exists ? (st.st_mode & 0777) : (0666 & ~current_umask());
  if (::fchmod(fd_, mode) != 0) {
    const int e = errno;
    discard();
    throw InputError(path_, 0, "", "cannot set the output's permissions: " + errno_text(e));
  }
  if (exists && ::geteuid() == 0) {
    // Keep the owner, as an in-place write would (only root can change it).
    if (::fchown(fd_, st.st_uid, st.st_gid) != 0) { /* best effort */ }
  }
  buf_.attach(fd_);
}

void AtomicOutputFile::discard() noexcept {
  if (owns_fd_ && fd_ >= 0) ::close(fd_);
  fd_ = -1;
  owns_fd_ = false;
  if (!temp_path_.empty()) {
    ::unlink(temp_path_.c_str());
    unregister_temp(slot_);
    slot_ = -1;
    temp_path_.clear();
  }
}

AtomicOutputFile::~AtomicOutputFile() {
  if (committed_) return;
  if (temp_path_.empty()) out_.flush();  // a stream: what was written goes out
  discard();
}

void AtomicOutputFile::commit() {
  out_.flush();
  const bool ok = bool(out_) && !buf_.failed();
  if (temp_path_.empty()) {  // a stream
    if (owns_fd_ && fd_ >= 0 && ::close(fd_) != 0 && ok) {
      fd_ = -1;
      owns_fd_ = false;
      throw std::runtime_error("write failed: " + path_ + ": " + errno_text(errno));
    }
    fd_ = -1;
    owns_fd_ = false;
    committed_ = true;
    if (!ok) throw std::runtime_error("write failed: " + path_);
    return;
  }
  if (!ok) throw std::runtime_error("write failed: " + path_);
  if (::fsync(fd_) != 0) throw std::runtime_error("write failed (fsync): " + path_ + ": " + errno_text(errno));
  const int fd = fd_;
  fd_ = -1;
  owns_fd_ = false;
  if (::close(fd) != 0) throw std::runtime_error("write failed (close): " + path_ + ": " + errno_text(errno));
  if (::rename(temp_path_.c_str(), target_.c_str()) != 0)
    throw std::runtime_error("cannot rename " + temp_path_ + " to " + target_ + ": " + errno_text(errno));
  unregister_temp(slot_);
  slot_ = -1;
  temp_path_.clear();
  committed_ = true;
}

}  // namespace roughride
