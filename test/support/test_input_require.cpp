// require_input.hpp: a missing test input skips with its reason, and under
// USV_FUSION_REQUIRE_ALL=1 (CI) fails with it. The test runs this program again with a probe test
// whose input is missing (registered only when USV_FUSION_REQUIRE_PROBE is set), and reads the
// exit status and output.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "support/require_input.hpp"

namespace fs = std::filesystem;

namespace {
class MissingInputProbe : public ::testing::Test {
 public:
  void TestBody() override {
    USV_FUSION_REQUIRE_INPUT(fs::exists("/no/such/input/capture.log"),
                             "probe input /no/such/input/capture.log" << " is absent");
    ADD_FAILURE() << "reached the body although the input is missing";
  }
};

const bool kProbeRegistered = [] {
  if (std::getenv("USV_FUSION_REQUIRE_PROBE") != nullptr)
    ::testing::RegisterTest("RequireInputProbe", "MissingInput", nullptr, nullptr, __FILE__, __LINE__,
                            []() -> ::testing::Test* { return new MissingInputProbe; });
  return true;
}();

struct ProbeRun {
  int status = -1;
  std::string out;
};

/// This program, again, with `env` before it, running only the probe.
ProbeRun run_probe(const std::string& env) {
  const fs::path self = fs::read_symlink("/proc/self/exe");
  const fs::path out = fs::temp_directory_path() / ("require_probe_" + std::to_string(::getpid()) + ".txt");
  const std::string cmd = "env -u USV_FUSION_REQUIRE_ALL USV_FUSION_REQUIRE_PROBE=1 " + env + " " + self.string() +
                          " --gtest_filter=RequireInputProbe.MissingInput > " + out.string() + " 2>&1";
  const int rc = std::system(cmd.c_str());
  ProbeRun r;
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  std::ifstream in(out);
  std::ostringstream s;
  s << in.rdbuf();
  r.out = s.str();
  fs::remove(out);
  return r;
}
}  // namespace

TEST(RequireInput, MissingInputSkipsWithItsReason) {
  ASSERT_TRUE(kProbeRegistered);
  for (const char* env : {"", "USV_FUSION_REQUIRE_ALL=0", "USV_FUSION_REQUIRE_ALL="}) {
    const ProbeRun r = run_probe(env);
    EXPECT_EQ(r.status, 0) << env << "\n" << r.out;
    EXPECT_NE(r.out.find("[  SKIPPED ] RequireInputProbe.MissingInput"), std::string::npos) << env << "\n" << r.out;
    EXPECT_NE(r.out.find("probe input /no/such/input/capture.log is absent"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("USV_FUSION_REQUIRE_ALL=1"), std::string::npos) << r.out;  // says how to make it fail
    EXPECT_EQ(r.out.find("reached the body"), std::string::npos) << r.out;
  }
}

TEST(RequireInput, MissingInputFailsUnderRequireAll) {
  const ProbeRun r = run_probe("USV_FUSION_REQUIRE_ALL=1");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("[  FAILED  ] RequireInputProbe.MissingInput"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("missing test input (USV_FUSION_REQUIRE_ALL=1, so this fails): "
                       "probe input /no/such/input/capture.log is absent"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("reached the body"), std::string::npos) << r.out;
}

TEST(RequireInput, PresentInputRunsTheBody) {
  bool reached = false;
  [&] {
    USV_FUSION_REQUIRE_INPUT(fs::exists(USV_FUSION_TEST_DATA_DIR), "test data at " << USV_FUSION_TEST_DATA_DIR);
    reached = true;
  }();
  EXPECT_TRUE(reached);
  EXPECT_FALSE(::testing::Test::IsSkipped());
}
