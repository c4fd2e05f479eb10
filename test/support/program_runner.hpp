#pragma once
// Runs a built example program from a test without a shell: an argument vector (paths with
// quotes and spaces arrive as they are), standard output and error captured in files, optional
// file-size limit and extra environment, and a watchdog that kills a hung program (a hang is a
// failure with a reason, not a stuck test run).
#include <fcntl.h>
#include <csignal>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "support/require_input.hpp"

namespace usv_fusion::test {

/// A built example program (build-dir/examples/<name>).
inline std::filesystem::path example_program(const std::string& name) {
  return std::filesystem::path(USV_FUSION_BINARY_DIR) / "examples" / name;
}

/// At the top of a TEST: skip (or fail under USV_FUSION_REQUIRE_ALL=1) when the program is not built.
#define USV_FUSION_REQUIRE_PROGRAM(path) \
  USV_FUSION_REQUIRE_INPUT(std::filesystem::exists(path), "program not built at " << (path).string())

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

#if defined(__SANITIZE_ADDRESS__)
// Under ASan + UBSan (scripts/sanitize.sh) the programs run several times slower: a quick run of
// simulate_scenarios (one seed per scenario) went past 120 s there.
inline constexpr double kDefaultTimeoutS = 900.0;
#else
inline constexpr double kDefaultTimeoutS = 120.0;
#endif

struct RunOptions {
  std::string stdin_path = "/dev/null";
  std::string stdout_path;                 // empty: a scratch file (Run::out)
  long file_size_limit_bytes = -1;         // RLIMIT_FSIZE for the program (-1: none)
  std::vector<std::pair<std::string, std::string>> env;  // set in the program's environment
  std::string cwd;                         // empty: the test's
  double timeout_s = kDefaultTimeoutS;
};

struct Run {
  int exit_code = -1;    // -1 unless it exited
  int signal = 0;        // the signal that ended it
  bool timed_out = false;
  std::string out, err;  // standard output (unless redirected) and standard error
  std::string describe() const {
    std::ostringstream s;
    if (timed_out) s << "timed out; ";
    if (signal) s << "killed by signal " << signal << "; ";
    s << "exit " << exit_code << "; stderr:\n" << err;
    return s.str();
  }
};

/// Runs program with args; standard error (and output) read back when it ends.
inline Run run_program(const std::filesystem::path& program, const std::vector<std::string>& args,
                       const RunOptions& o = {}) {
  namespace fs = std::filesystem;
  static int counter = 0;
  const fs::path base = fs::temp_directory_path() / ("usv_run_" + std::to_string(::getpid()) + "_" + std::to_string(++counter));
  const std::string out_path = o.stdout_path.empty() ? base.string() + ".out" : o.stdout_path;
  const std::string err_path = base.string() + ".err";
  std::vector<std::string> argv_s{program.string()};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  argv.reserve(argv_s.size() + 1);
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);

  Run r;
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int in = ::open(o.stdin_path.c_str(), O_RDONLY);
    const int out = ::open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = ::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (in < 0 || out < 0 || err < 0) ::_exit(126);
    ::dup2(in, 0);
    ::dup2(out, 1);
    ::dup2(err, 2);
    for (const auto& [k, v] : o.env) ::setenv(k.c_str(), v.c_str(), 1);
    if (!o.cwd.empty() && ::chdir(o.cwd.c_str()) != 0) ::_exit(126);
    if (o.file_size_limit_bytes >= 0) {
      const rlimit lim{static_cast<rlim_t>(o.file_size_limit_bytes), static_cast<rlim_t>(o.file_size_limit_bytes)};
      ::setrlimit(RLIMIT_FSIZE, &lim);
    }
    ::signal(SIGXFSZ, SIG_DFL);  // as a shell would leave it: the program must handle the limit itself
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  int status = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(o.timeout_s);
  for (;;) {
    const pid_t w = ::waitpid(pid, &status, WNOHANG);
    if (w == pid) break;
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      r.timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  if (o.stdout_path.empty()) {
    r.out = slurp(out_path);
    std::filesystem::remove(out_path);
  }
  r.err = slurp(err_path);
  std::filesystem::remove(err_path);
  return r;
}

/// A scratch directory for one test, removed with everything in it when the object goes.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name)
      : path_(std::filesystem::temp_directory_path() / ("usv_" + name + "_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::permissions(path_, std::filesystem::perms::owner_all, std::filesystem::perm_options::add, ec);
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& f) const { return path_ / f; }
  /// The names of the files in it (sorted).
  std::vector<std::string> files() const {
    std::vector<std::string> v;
    for (const auto& e : std::filesystem::directory_iterator(path_)) v.push_back(e.path().filename().string());
    std::sort(v.begin(), v.end());
    return v;
  }

 private:
  std::filesystem::path path_;
};

}  // namespace usv_fusion::test
