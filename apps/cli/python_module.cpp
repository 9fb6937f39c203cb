#include "python_module.hpp"

#include <fmt/format.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iterator>
#include <fstream>
#include <stdexcept>

#include "roughride/error.hpp"
#include "roughride/version.hpp"

extern char** environ;

#ifndef ROUGHRIDE_PYTHON_EXECUTABLE
#define ROUGHRIDE_PYTHON_EXECUTABLE "python3"
#endif
#ifndef ROUGHRIDE_BUILD_PYTHON_DIR
#define ROUGHRIDE_BUILD_PYTHON_DIR ""
#endif
#ifndef ROUGHRIDE_INSTALL_PYTHON_DIR
#define ROUGHRIDE_INSTALL_PYTHON_DIR ""
#endif

namespace roughride::cli {

namespace {

// The child that stopping signals go to while this process waits for it.
volatile sig_atomic_t g_child = 0;
constexpr int kForwarded[] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT};

void forward_signal(int sig) {
  if (g_child > 0) ::kill(pid_t(g_child), sig);
}

// pid > 0: forward to it (a signal this process ignores, as under nohup,
// stays ignored); 0: the dispositions from before.
void forward_stop_signals_to(pid_t pid) {
  static struct sigaction before[std::size(kForwarded)];
  static bool installed = false;
  if (pid > 0 && !installed) {
    for (std::size_t i = 0; i < std::size(kForwarded); ++i) {
      ::sigaction(kForwarded[i], nullptr, &before[i]);
      if (before[i].sa_handler == SIG_IGN) continue;
      struct sigaction sa {};
      sa.sa_handler = forward_signal;
      sigemptyset(&sa.sa_mask);
      ::sigaction(kForwarded[i], &sa, nullptr);
    }
    installed = true;
  } else if (pid == 0 && installed) {
    for (std::size_t i = 0; i < std::size(kForwarded); ++i) ::sigaction(kForwarded[i], &before[i], nullptr);
    installed = false;
  }
  g_child = pid;
}

std::vector<std::string> g_command_line;

// Run by the interpreter before the module: a missing package becomes a
// sentence saying what to install, not a traceback. argv: the module, then
// the imports it needs as "module:debian-package,…", then its arguments.
constexpr const char* kBootstrap = R"(import sys, runpy, importlib
try:
    import roughride
except ImportError as e:
    sys.stderr.write("roughride: this verb needs the roughride Python package, which this interpreter (%s) cannot "
                     "import (%s). Build it with `make build` after scripts/install-deps.sh (Debian: python3-dev "
                     "pybind11-dev python3-numpy), or install it with `make install`.\n" % (sys.executable, e))
    sys.exit(1)
for need in filter(None, sys.argv[2].split(",")):
    name, package = need.split(":")
    try:
        importlib.import_module(name)
    except ImportError:
        sys.stderr.write("roughride: this verb needs %s: apt-get install %s\n" % (name, package))
        sys.exit(1)
module = sys.argv[1]
sys.argv = [module] + sys.argv[3:]
runpy.run_module(module, run_name="__main__", alter_sys=True)
)";

std::string shell_quote(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-+=/.,:@%") ==
                        std::string::npos)
    return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// A private temporary directory, removed with everything in it.
class TemporaryDirectory {
 public:
  TemporaryDirectory() {
    const char* base = std::getenv("TMPDIR");
    std::string tmpl = std::string(base && *base ? base : "/tmp") + "/roughride-report-XXXXXX";
    std::vector<char> buf(tmpl.begin(), tmpl.end());
    buf.push_back('\0');
    if (!mkdtemp(buf.data())) throw std::runtime_error(fmt::format("cannot create a temporary directory: {}", std::strerror(errno)));
    path_ = buf.data();
  }
  ~TemporaryDirectory() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TemporaryDirectory(const TemporaryDirectory&) = delete;
  TemporaryDirectory& operator=(const TemporaryDirectory&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

void write_json_file(const std::string& path, const nlohmann::json& j) {
  std::ofstream out(path);
  out << j.dump();
  if (!out.flush()) throw std::runtime_error(fmt::format("cannot write {}", path));
}

}  // namespace

void set_command_line(int argc, char** argv) { g_command_line.assign(argv, argv + argc); }
const std::vector<std::string>& command_line() { return g_command_line; }

std::string command_line_for_report() {
  std::string s;
  for (std::size_t i = 0; i < g_command_line.size(); ++i) {
    const std::string& a = g_command_line[i];
    if (a == "--html") {
      ++i;  // and its value
      continue;
    }
    if (a.rfind("--html=", 0) == 0) continue;
    std::string word = i == 0 ? std::string("roughride") : a;
    s += (s.empty() ? "" : " ") + shell_quote(word);
  }
  return s;
}

int run_python_module(const std::string& module, const std::vector<std::string>& args, const std::string& needs) {
  const char* override_exe = std::getenv("ROUGHRIDE_PYTHON");
  const std::string exe = override_exe && *override_exe ? override_exe : ROUGHRIDE_PYTHON_EXECUTABLE;
  // The package this CLI was built with comes first.
  std::string path;
  for (const std::string& dir : {std::string(ROUGHRIDE_BUILD_PYTHON_DIR), std::string(ROUGHRIDE_INSTALL_PYTHON_DIR)}) {
    std::error_code ec;
    if (!dir.empty() && std::filesystem::is_directory(dir + "/roughride", ec)) path += (path.empty() ? "" : ":") + dir;
  }
  if (const char* old = std::getenv("PYTHONPATH"); old && *old) path += (path.empty() ? "" : ":") + std::string(old);

  std::vector<std::string> env_strings;
  for (char** e = environ; *e; ++e)
    if (std::strncmp(*e, "PYTHONPATH=", 11) != 0) env_strings.emplace_back(*e);
  if (!path.empty()) env_strings.push_back("PYTHONPATH=" + path);
  env_strings.push_back("MPLBACKEND=Agg");
  std::vector<char*> envp;
  for (auto& s : env_strings) envp.push_back(s.data());
  envp.push_back(nullptr);

  std::vector<std::string> argv_strings = {exe, "-c", kBootstrap, module, needs};
  argv_strings.insert(argv_strings.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& s : argv_strings) argv.push_back(s.data());
  argv.push_back(nullptr);

  // The child runs in its own process group, and the stopping signals that
  // reach this process (from `timeout`, a scheduler, the terminal's Ctrl-C)
  // are forwarded to it once: it stops cleanly (the network study keeps the
  // rows written so far) and its exit status becomes this process's.
  // The signals stay blocked from before the spawn until the handlers are
  // in place, so none falls between (the child starts with the old mask).
  sigset_t stops, old_mask;
  sigemptyset(&stops);
  for (int sig : kForwarded) sigaddset(&stops, sig);
  ::sigprocmask(SIG_BLOCK, &stops, &old_mask);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK);
  posix_spawnattr_setpgroup(&attr, 0);
  posix_spawnattr_setsigmask(&attr, &old_mask);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, exe.c_str(), nullptr, &attr, argv.data(), envp.data());
  posix_spawnattr_destroy(&attr);
  if (rc == 0) forward_stop_signals_to(pid);
  ::sigprocmask(SIG_SETMASK, &old_mask, nullptr);
  if (rc != 0)
    throw std::runtime_error(fmt::format("cannot run the Python interpreter '{}' ({}): this verb needs Python 3 "
                                         "with the roughride package (apt-get install python3, then make build), "
                                         "or set ROUGHRIDE_PYTHON",
                                         exe, std::strerror(rc)));
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) {
      const int e = errno;
      forward_stop_signals_to(0);
      throw std::runtime_error(fmt::format("waiting for Python: {}", std::strerror(e)));
    }
  forward_stop_signals_to(0);
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 1;
}

void write_html_report(const std::string& kind, const nlohmann::json& result, const nlohmann::json& inputs,
                       const std::string& html_path) {
  TemporaryDirectory dir;
  const std::string data = dir.path() + "/result.json", in = dir.path() + "/inputs.json";
  nlohmann::json full_inputs = inputs;
  full_inputs["version"] = std::string(kVersion);
  full_inputs["command"] = command_line_for_report();
  write_json_file(data, result);
  write_json_file(in, full_inputs);
  const int rc = run_python_module("roughride.report", {kind, "--result", data, "--inputs", in, "-o", html_path}, kNeedsMatplotlib);
  if (rc == 2) throw InputError(html_path, 0, "--html", "the report could not be written (see the message above)");
  if (rc != 0) throw std::runtime_error(fmt::format("the HTML report {} was not written (see the message above)", html_path));
}

}  // namespace roughride::cli
