#pragma once
// Runs a program with an argument vector, without a shell (posix_spawnp): no argument is ever
// parsed as shell syntax, so a path with quotes, spaces or ';' is passed as it is.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <string>
#include <vector>

extern char** environ;  // NOLINT(readability-redundant-declaration): <unistd.h> has it only under _GNU_SOURCE

namespace usv_fusion::program {

struct ProgramResult {
  int spawn_error = 0;  // errno when the program could not be started
  bool exited = false;  // it ran and exited (exit_code); otherwise a signal ended it
  int exit_code = -1;
  int signal = 0;
  bool ok() const { return spawn_error == 0 && exited && exit_code == 0; }
  /// "exit status 1", "killed by signal 9 (Killed)", "cannot start: No such file or directory".
  std::string describe() const {
    if (spawn_error) return std::string("cannot start: ") + std::strerror(spawn_error);
    if (exited) return "exit status " + std::to_string(exit_code);
    return "killed by signal " + std::to_string(signal) + " (" + strsignal(signal) + ")";
  }
};

/// Runs argv[0] (searched on PATH when it has no '/') with argv, the caller's environment and
/// standard streams, and waits for it.
inline ProgramResult run_program(const std::vector<std::string>& argv) {
  ProgramResult r;
  if (argv.empty()) {
    r.spawn_error = EINVAL;
    return r;
  }
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int err = ::posix_spawnp(&pid, args[0], nullptr, nullptr, args.data(), environ);
  if (err != 0) {
    r.spawn_error = err;
    return r;
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      r.spawn_error = errno;
      return r;
    }
  }
  if (WIFEXITED(status)) {
    r.exited = true;
    r.exit_code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    r.signal = WTERMSIG(status);
  }
  return r;
}

}  // namespace usv_fusion::program
