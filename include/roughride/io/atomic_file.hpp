// Output files that appear whole or not at all.
//
// A regular file (or a name that does not exist yet) is written through a
// temporary created exclusively (mkstemp, O_EXCL) in the target's directory,
// given the target's permission bits (a new file gets 0666 less the umask),
// fsync'ed and renamed over the target on commit(). A symbolic link is
// followed: its final target is written and the link kept. Anything that is
// not a regular file (a FIFO, /dev/stdout, a terminal) is written straight
// through, and "-" is standard output. A directory is an InputError.
//
// If the object is destroyed without commit() (an error was thrown), the
// temporary is removed, so a failed run never leaves a partial file behind;
// every signal whose default action ends the process (SIGINT, SIGTERM,
// SIGHUP, SIGQUIT, SIGPIPE, SIGXFSZ, SIGXCPU, SIGUSR1/2, the timers) removes
// live temporaries too (an async-signal-safe registry, then the signal is
// re-raised with its default action; a signal the program ignores or
// handles itself is left alone).
//
// The rename makes a new file (a new inode): another hard link to the old
// target keeps the old contents, and only the permission bits (0777) are
// carried over, never setuid, setgid or sticky: an output is data.
#pragma once

#include <ostream>
#include <streambuf>
#include <string>
#include <vector>

namespace roughride {

namespace detail {
// A buffered std::streambuf over a POSIX file descriptor.
class FdStreambuf : public std::streambuf {
 public:
  FdStreambuf();
  void attach(int fd) { fd_ = fd; }
  bool failed() const { return failed_; }
  int sync() override;

 protected:
  int_type overflow(int_type ch) override;
  std::streamsize xsputn(const char* s, std::streamsize n) override;

 private:
  bool write_all(const char* p, std::size_t n);
  int fd_ = -1;
  bool failed_ = false;
  std::vector<char> buf_;
};
}  // namespace detail

class AtomicOutputFile {
 public:
  explicit AtomicOutputFile(std::string path);
  ~AtomicOutputFile();
  AtomicOutputFile(const AtomicOutputFile&) = delete;
  AtomicOutputFile& operator=(const AtomicOutputFile&) = delete;

  std::ostream& stream() { return out_; }
  const std::string& path() const { return path_; }
  // Flushes, fsyncs and renames onto the target path (regular files), or
  // flushes (streams). Throws on I/O failure.
  void commit();

 private:
  void discard() noexcept;
  std::string path_;
  std::string target_;     // the file written: path_ with its symlinks followed
  std::string temp_path_;  // empty when writing straight through
  int fd_ = -1;
  bool owns_fd_ = false;
  int slot_ = -1;  // signal-cleanup registry slot of temp_path_
  detail::FdStreambuf buf_;
  std::ostream out_;
  bool committed_ = false;
};

}  // namespace roughride
