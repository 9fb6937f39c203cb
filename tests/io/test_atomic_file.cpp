// AtomicOutputFile: regular files through an exclusive temporary (mode kept,
// nothing left behind on failure or SIGTERM), symbolic links followed,
// FIFOs and "-" written straight through, directories refused.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "roughride/error.hpp"
#include "roughride/io/atomic_file.hpp"
#include "cli_util.hpp"

using namespace roughride;
namespace fs = std::filesystem;

namespace {

// A fresh empty directory per test.
fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(testing::TempDir()) / ("roughride_atomic_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Names in a directory other than `keep`.
std::vector<std::string> others(const fs::path& dir, const std::vector<std::string>& keep) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (std::find(keep.begin(), keep.end(), n) == keep.end()) out.push_back(n);
  }
  return out;
}

// Runs fn in a forked child, which then ends with _exit(0) (unless fn ends
// it otherwise); returns the child's pid.
template <class Fn>
pid_t in_child(Fn fn) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    fn();
    ::_exit(0);
  }
  return pid;
}

}  // namespace

TEST(AtomicOutputFile, WritesRegularFileWithoutLeftovers) {
  const fs::path d = fresh_dir("regular");
  const fs::path p = d / "out.csv";
  {
    AtomicOutputFile f(p.string());
    f.stream() << "x,z\n" << std::string(200000, 'a') << "\n";
    // Nothing appears under the target's name before commit.
    EXPECT_FALSE(fs::exists(p));
    f.commit();
  }
  EXPECT_EQ(slurp(p), "x,z\n" + std::string(200000, 'a') + "\n");
  EXPECT_TRUE(others(d, {"out.csv"}).empty());
}

TEST(AtomicOutputFile, NewFileGetsUmaskMode) {
  const fs::path d = fresh_dir("umask");
  const mode_t old = ::umask(027);
  {
    AtomicOutputFile f((d / "new.txt").string());
    f.stream() << "1\n";
    f.commit();
  }
  ::umask(old);
  struct stat st {};
  ASSERT_EQ(::stat((d / "new.txt").c_str(), &st), 0);
  // The umask was read once per process: accept the process's first umask or 027.
  const mode_t mode = st.st_mode & 0777;
  EXPECT_TRUE(mode == (0666 & ~old) || mode == 0640) << std::oct << mode;
}

TEST(AtomicOutputFile, KeepsTheTargetsMode) {
  const fs::path d = fresh_dir("mode");
  const fs::path p = d / "secret.csv";
  std::ofstream(p) << "old\n";
  ASSERT_EQ(::chmod(p.c_str(), 0600), 0);
  {
    AtomicOutputFile f(p.string());
    f.stream() << "new\n";
    f.commit();
  }
  struct stat st {};
  ASSERT_EQ(::stat(p.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, mode_t(0600));
  EXPECT_EQ(slurp(p), "new\n");
}

TEST(AtomicOutputFile, FollowsSymlinkAndKeepsIt) {
  const fs::path d = fresh_dir("symlink");
  fs::create_directories(d / "real");
  const fs::path target = d / "real" / "data.csv";
  std::ofstream(target) << "old\n";
  fs::create_symlink("real/data.csv", d / "link.csv");
  {
    AtomicOutputFile f((d / "link.csv").string());
    f.stream() << "new\n";
    f.commit();
  }
  EXPECT_TRUE(fs::is_symlink(d / "link.csv"));
  EXPECT_EQ(slurp(target), "new\n");
  EXPECT_TRUE(others(d / "real", {"data.csv"}).empty());
  // A dangling link creates its target.
  fs::create_symlink("real/fresh.csv", d / "dangling.csv");
  {
    AtomicOutputFile f((d / "dangling.csv").string());
    f.stream() << "fresh\n";
    f.commit();
  }
  EXPECT_TRUE(fs::is_symlink(d / "dangling.csv"));
  EXPECT_EQ(slurp(d / "real" / "fresh.csv"), "fresh\n");
}

TEST(AtomicOutputFile, WritesFifoStraightThrough) {
  const fs::path d = fresh_dir("fifo");
  const fs::path p = d / "pipe";
  ASSERT_EQ(::mkfifo(p.c_str(), 0600), 0);
  std::string got;
  std::thread reader([&] {
    std::ifstream in(p, std::ios::binary);  // blocks until the writer opens
    std::ostringstream ss;
    ss << in.rdbuf();
    got = ss.str();
  });
  const std::string text = "t,a\n" + std::string(300000, 'b') + "\n";  // larger than a pipe buffer
  {
    AtomicOutputFile f(p.string());
    f.stream() << text;
    f.commit();
  }
  reader.join();
  EXPECT_EQ(got, text);
  struct stat st {};
  ASSERT_EQ(::lstat(p.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));  // not replaced by a regular file
  EXPECT_TRUE(others(d, {"pipe"}).empty());
}

TEST(AtomicOutputFile, DashAndDevStdoutWriteStandardOutput) {
  const fs::path d = fresh_dir("stdout");
  for (const char* name : {"-", "/dev/stdout"}) {
    const fs::path captured = d / "captured.txt";
    const pid_t pid = in_child([&] {
      const int fd = ::open(captured.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
      if (fd < 0 || ::dup2(fd, STDOUT_FILENO) < 0) ::_exit(3);
      try {
        AtomicOutputFile f(name);
        f.stream() << "via " << name << "\n";
        f.commit();
      } catch (...) {
        ::_exit(4);
      }
    });
    ASSERT_GE(pid, 0);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0) << name;
    EXPECT_EQ(slurp(captured), std::string("via ") + name + "\n");
    EXPECT_TRUE(others(d, {"captured.txt"}).empty()) << name;
  }
}

TEST(AtomicOutputFile, DirectoryIsAnInputError) {
  const fs::path d = fresh_dir("directory");
  try {
    AtomicOutputFile f(d.string());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), d.string());
    EXPECT_NE(std::string(e.what()).find("directory"), std::string::npos);
  }
  EXPECT_THROW(AtomicOutputFile((d / "no" / "such" / "dir.csv").string()), InputError);
}

TEST(AtomicOutputFile, NoTemporaryLeftOnFailure) {
  const fs::path d = fresh_dir("failure");
  const fs::path p = d / "keep.csv";
  std::ofstream(p) << "previous\n";
  try {
    AtomicOutputFile f(p.string());
    f.stream() << "half a result";
    throw InputError("boom");
  } catch (const InputError&) {
  }
  EXPECT_EQ(slurp(p), "previous\n");
  EXPECT_TRUE(others(d, {"keep.csv"}).empty());
  {
    AtomicOutputFile f((d / "never.csv").string());
    f.stream() << "x";
  }
  EXPECT_FALSE(fs::exists(d / "never.csv"));
  EXPECT_TRUE(others(d, {"keep.csv"}).empty());
}

TEST(AtomicOutputFile, TemporaryIsExclusiveAndUnpredictable) {
  const fs::path d = fresh_dir("exclusive");
  AtomicOutputFile a((d / "same.csv").string());
  AtomicOutputFile b((d / "same.csv").string());  // same process, same target: two temporaries
  EXPECT_EQ(others(d, {}).size(), 2u);
  for (const auto& n : others(d, {})) EXPECT_EQ(n.find(std::to_string(::getpid())), std::string::npos) << n;
}

// Every signal whose default action ends the process removes the
// temporary, and the process still ends by that signal, re-raised so that
// the parent sees it (SIGPIPE quietly, as a writer whose reader went away).
class AtomicOutputFileSignals : public testing::TestWithParam<int> {};

TEST_P(AtomicOutputFileSignals, EveryTerminatingSignalRemovesTheTemporary) {
  const int sig = GetParam();
  const fs::path d = fresh_dir("signal_" + std::to_string(sig));
  const fs::path p = d / "big.csv";
  const pid_t pid = in_child([&] {
    // A core file (SIGQUIT, SIGXFSZ) would land in the working folder.
    struct rlimit no_core {0, 0};
    ::setrlimit(RLIMIT_CORE, &no_core);
    AtomicOutputFile f(p.string());
    f.stream() << std::string(100000, 'z');
    f.stream().flush();
    ::raise(sig);
    ::_exit(5);  // not reached
  });
  ASSERT_GE(pid, 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << status;
  EXPECT_EQ(WTERMSIG(status), sig);
  EXPECT_TRUE(others(d, {}).empty()) << "signal " << sig << " left a temporary";
}

INSTANTIATE_TEST_SUITE_P(Signals, AtomicOutputFileSignals,
                         testing::Values(SIGTERM, SIGINT, SIGHUP, SIGQUIT, SIGPIPE, SIGXFSZ, SIGXCPU, SIGUSR1, SIGUSR2,
                                         SIGALRM, SIGVTALRM, SIGPROF));

TEST(AtomicOutputFile, OnlyThePermissionBitsCarryOver) {
  const fs::path d = fresh_dir("setuid");
  const fs::path p = d / "was-setuid";
  { std::ofstream(p) << "old"; }
  ASSERT_EQ(::chmod(p.c_str(), 04755 | 01000), 0);
  AtomicOutputFile f(p.string());
  f.stream() << "new";
  f.commit();
  struct stat st {};
  ASSERT_EQ(::stat(p.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0755u);
  EXPECT_EQ(slurp(p), "new");
}

#ifdef ROUGHRIDE_BIN
// The CLI killed while it writes a large output leaves neither the target
// nor a temporary. The signal is sent once the temporary exists; if the run
// finishes first the test has nothing to check and is skipped.
TEST(AtomicOutputFile, CliKilledWhileWritingLeavesNothing) {
  const fs::path d = fresh_dir("cli_sigterm");
  const fs::path p = d / "road.csv";
  const pid_t pid = in_child([&] {
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, STDERR_FILENO);
    ::execl(ROUGHRIDE_BIN, ROUGHRIDE_BIN, "road", "generate", "--psd", "iso8608:C", "--length", "200000", "--dx",
            "0.05", "-o", p.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  });
  ASSERT_GE(pid, 0);
  bool seen = false;
  int status = 0;
  for (;;) {
    if (!others(d, {}).empty()) {
      seen = true;
      ::kill(pid, SIGTERM);
      break;
    }
    if (::waitpid(pid, &status, WNOHANG) == pid) break;
    ::usleep(1000);
  }
  if (seen) ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  if (!seen || WIFEXITED(status)) GTEST_SKIP() << "the run ended before the signal could be sent";
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(WTERMSIG(status), SIGTERM);
  // No temporary is left; the target exists only if the signal came after
  // the rename (the output was complete by then).
  EXPECT_TRUE(others(d, {"road.csv"}).empty());
}

TEST(AtomicOutputFile, CliDirectoryAsOutputIsExitTwo) {
  const fs::path d = fresh_dir("cli_directory");
  const test::CliRun r = test::run_cli("road generate --psd iso8608:C --length 100 -o " + d.string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("is a directory"), std::string::npos) << r.out;
}
#endif
