// program/ headers: OutputFile replaces a file whole or not at all and
// names the path and reason of every failure; same_regular_file sees through symlinks and hard
// links; run_program passes arguments without a shell.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>

#include "support/program_runner.hpp"
#include "usv_fusion/program/guarded_main.hpp"
#include "usv_fusion/program/output_file.hpp"
#include "usv_fusion/program/run_program.hpp"

namespace fs = std::filesystem;
using namespace usv_fusion;
using usv_fusion::test::ScratchDir;
using usv_fusion::test::slurp;

namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const program::Error& e) {
    return e.what();
  }
  return "no error";
}

/// Runs f in a child process; its exit status (or 128 + the signal that ended it).
int in_child(const std::function<int()>& f) {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(f());
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace

TEST(OutputFile, ThePathChangesOnlyAtCommit) {
  ScratchDir d("of_commit");
  const std::string p = (d / "out.csv").string();
  { std::ofstream(p) << "old\n"; }
  {
    program::OutputFile f(p);
    f.stream() << "new contents\n";
    for (int i = 0; i < 100000; ++i) f.stream() << i << '\n';  // larger than the buffer
    EXPECT_EQ(slurp(p), "old\n") << "changed before commit";
    EXPECT_TRUE(fs::exists(p + ".tmp." + std::to_string(::getpid())));
    f.commit();
  }
  const std::string text = slurp(p);
  EXPECT_EQ(text.rfind("new contents\n0\n1\n", 0), 0u);
  EXPECT_EQ(text.substr(text.size() - 6), "99999\n");
  EXPECT_EQ(d.files(), std::vector<std::string>{"out.csv"});
}

TEST(OutputFile, WithoutCommitNothingChangesAndNoTemporaryIsLeft) {
  ScratchDir d("of_abort");
  const std::string p = (d / "out.csv").string();
  { std::ofstream(p) << "old\n"; }
  {
    program::OutputFile f(p);
    f.stream() << "half a row,";
  }
  EXPECT_EQ(slurp(p), "old\n");
  {
    program::OutputFile f((d / "new.csv").string());
    f.stream() << "x";
    f.abort();
  }
  EXPECT_EQ(d.files(), std::vector<std::string>{"out.csv"});
}

TEST(OutputFile, FailuresNameThePathAndTheReason) {
  ScratchDir d("of_fail");
  EXPECT_EQ(error_of([&] { program::OutputFile f(d.path().string()); }),
            "cannot write '" + d.path().string() + "': Is a directory");
  EXPECT_EQ(error_of([&] { program::OutputFile f((d / "no" / "x.csv").string()); }),
            "cannot write '" + (d / "no" / "x.csv").string() + "': No such file or directory");
  EXPECT_EQ(error_of([&] {
              program::OutputFile f("/dev/full");
              f.stream() << "x";
              f.commit();
            }),
            "cannot write '/dev/full': No space left on device");
  // A file-size limit (in a child, so the limit and the signal disposition stay there).
  const std::string p = (d / "big.csv").string();
  const int rc = in_child([&] {
    program::prepare_signals_for_output();
    const rlimit lim{4096, 4096};
    ::setrlimit(RLIMIT_FSIZE, &lim);
    const std::string msg = error_of([&] {
      program::OutputFile f(p);
      for (int i = 0; i < 10000; ++i) f.stream() << "0123456789\n";
      f.commit();
    });
    return msg == "cannot write '" + p + "': File too large" ? 0 : 1;
  });
  EXPECT_EQ(rc, 0);
  EXPECT_TRUE(d.files().empty()) << "a half file or a temporary was left";
}

TEST(OutputFile, ASignalRemovesTheTemporary) {
  ScratchDir d("of_signal");
  const std::string p = (d / "out.csv").string();
  const int rc = in_child([&] {
    program::prepare_signals_for_output();
    program::OutputFile f(p);
    f.stream() << "partial";
    f.stream().flush();
    ::raise(SIGTERM);
    return 0;
  });
  EXPECT_EQ(rc, 128 + SIGTERM) << "the program must still die of the signal";
  EXPECT_TRUE(d.files().empty());
}

TEST(OutputFile, SymlinksAreFollowedAndPermissionsKept) {
  ScratchDir d("of_link");
  const std::string target = (d / "real.csv").string();
  { std::ofstream(target) << "old"; }
  fs::permissions(target, fs::perms::owner_read | fs::perms::owner_write);
  fs::create_symlink("real.csv", d / "link.csv");
  program::OutputFile f((d / "link.csv").string());
  f.stream() << "new";
  f.commit();
  EXPECT_TRUE(fs::is_symlink(d / "link.csv"));
  EXPECT_EQ(slurp(target), "new");
  EXPECT_EQ(fs::status(target).permissions() & fs::perms::all, fs::perms::owner_read | fs::perms::owner_write);
}

TEST(OutputFile, AFileTheUserMayNotWriteIsRefusedNotReplaced) {
  ScratchDir d("of_readonly");
  fs::permissions(d.path(), fs::perms::all);  // anyone may create files here, so only the file protects itself
  const std::string p = (d / "protected.csv").string();
  { std::ofstream(p) << "keep"; }
  fs::permissions(p, fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
  const int rc = in_child([&] {
    if (::getuid() == 0 && (::setgid(65534) != 0 || ::setuid(65534) != 0)) return 2;  // root writes anything
    return error_of([&] { program::OutputFile f(p); }) == "cannot write '" + p + "': Permission denied" ? 0 : 1;
  });
  if (rc == 2) GTEST_SKIP() << "running as root and cannot drop to uid 65534";
  EXPECT_EQ(rc, 0);
  EXPECT_EQ(slurp(p), "keep");
  EXPECT_EQ(d.files(), std::vector<std::string>{"protected.csv"});
}

TEST(OutputFile, NonRegularOutputsAndDevicePathsAreWrittenInPlace) {
  {
    program::OutputFile f("/dev/null");
    f.stream() << "x";
    f.commit();
  }
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  // /dev/stdout redirected to a file (as "prog --output /dev/stdout >> file" does): appended to that
  // file, which is neither replaced nor truncated.
  ScratchDir d("of_dev");
  const std::string p = (d / "redirected.csv").string();
  { std::ofstream(p) << "before\n"; }
  const auto inode = [](const std::string& f) {
    struct stat st {};
    ::stat(f.c_str(), &st);
    return st.st_ino;
  };
  const auto ino = inode(p);
  const int rc = in_child([&] {
    const int fd = ::open(p.c_str(), O_WRONLY | O_APPEND);
    if (fd < 0 || ::dup2(fd, 1) < 0) return 2;
    program::OutputFile f("/dev/stdout");
    f.stream() << "after\n";
    f.commit();
    return 0;
  });
  EXPECT_EQ(rc, 0);
  EXPECT_EQ(slurp(p), "before\nafter\n");
  EXPECT_EQ(inode(p), ino);
  EXPECT_EQ(d.files(), std::vector<std::string>{"redirected.csv"});
  EXPECT_NE(error_of([] { program::OutputFile f("/dev/usv_fusion_no_such_device"); }).find("No such file or directory"),
            std::string::npos) << "nothing is created under /dev";
  EXPECT_FALSE(fs::exists("/dev/usv_fusion_no_such_device"));
}

TEST(SameFile, SeesThroughLinksAndNotAcrossFiles) {
  ScratchDir d("same");
  const std::string a = (d / "a.log").string(), b = (d / "b.log").string();
  { std::ofstream(a) << "a"; }
  { std::ofstream(b) << "a"; }
  fs::create_symlink(a, d / "sym");
  fs::create_hard_link(a, d / "hard");
  fs::create_directories(d / "sub");
  EXPECT_TRUE(program::same_regular_file(a, a));
  EXPECT_TRUE(program::same_regular_file(a, (d / "sym").string()));
  EXPECT_TRUE(program::same_regular_file(a, (d / "hard").string()));
  EXPECT_TRUE(program::same_regular_file(a, (d / "sub" / ".." / "a.log").string()));
  EXPECT_FALSE(program::same_regular_file(a, b)) << "same contents, other file";
  EXPECT_FALSE(program::same_regular_file(a, (d / "missing").string()));
  EXPECT_FALSE(program::same_regular_file("/dev/null", "/dev/null")) << "not a regular file: no data to lose";
  EXPECT_EQ(program::input_error(a), 0);
  EXPECT_EQ(program::input_error(d.path().string()), EISDIR);
  EXPECT_EQ(program::input_error((d / "missing").string()), ENOENT);
}

TEST(RunProgram, ArgumentsArriveAsTheyAreWithoutAShell) {
  ScratchDir d("spawn");
  const std::string tricky = "a'; touch " + (d / "PWNED").string() + "; echo '$(touch x)`y`\" z";
  EXPECT_TRUE(program::run_program({"test", tricky, "=", tricky}).ok());
  const auto differ = program::run_program({"test", tricky, "=", "other"});
  EXPECT_TRUE(differ.exited);
  EXPECT_EQ(differ.exit_code, 1);
  EXPECT_EQ(differ.describe(), "exit status 1");
  EXPECT_TRUE(d.files().empty()) << "an argument was run as shell syntax";
  const auto missing = program::run_program({(d / "no_such_program").string()});
  EXPECT_EQ(missing.spawn_error, ENOENT);
  EXPECT_EQ(missing.describe(), "cannot start: No such file or directory");
  const auto killed = program::run_program({"sh", "-c", "kill -9 $$"});
  EXPECT_EQ(killed.signal, 9);
  EXPECT_FALSE(killed.ok());
}

// Every program's main() runs behind guarded_main: an exception nothing caught is status 1 and a
// named message, not std::terminate's abort (clang-tidy bugprone-exception-escape).
TEST(GuardedMain, AnExceptionNothingCaughtIsStatusOneAndAMessage) {
  char name[] = "prog";
  char* argv[] = {name, nullptr};
  testing::internal::CaptureStderr();
  const int rc = usv_fusion::program::guarded_main("prog", 1, argv, [](int, char**) -> int {
    throw std::runtime_error("the disk fell off");
  });
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(rc, usv_fusion::program::kExitFailure);
  EXPECT_EQ(err, "prog: internal error: the disk fell off\n");
  testing::internal::CaptureStderr();
  EXPECT_EQ(usv_fusion::program::guarded_main("prog", 1, argv, [](int, char**) -> int { throw 42; }),
            usv_fusion::program::kExitFailure);
  EXPECT_NE(testing::internal::GetCapturedStderr().find("prog: internal error"), std::string::npos);
  EXPECT_EQ(usv_fusion::program::guarded_main("prog", 1, argv, [](int argc, char**) { return argc + 6; }), 7);
}
