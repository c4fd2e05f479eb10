// Fuzz target: the YAML configuration loader, exactly as the programs use it
// (engine/config/yaml.hpp load_config_or_report on a file). Contract checked:
//   - it returns a configuration or reports; no other exception escapes (the programs catch
//     only ConfigError there: anything else would terminate fuse_log);
//   - a configuration it returns passes validate() and constructs a FusionEngine.
// The input is written to a private temporary file once per run (the programs read files).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <sstream>
#include <string>

#include <usv_fusion/engine.hpp>
#include <usv_fusion/engine/config/yaml.hpp>

#include "fuzz_check.hpp"

namespace {
const std::string& temp_path() {
  static const std::string p = [] {
    const char* dir = std::getenv("TMPDIR");
    return std::string(dir && *dir ? dir : "/tmp") + "/usv_fuzz_config_" + std::to_string(getpid()) + ".yaml";
  }();
  return p;
}
struct Cleanup {
  ~Cleanup() { std::remove(temp_path().c_str()); }
} cleanup;
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  {
    std::FILE* f = std::fopen(temp_path().c_str(), "wb");
    FUZZ_CHECK(f != nullptr);
    FUZZ_CHECK(std::fwrite(data, 1, size, f) == size);
    std::fclose(f);
  }
  std::ostringstream err;
  const auto cfg = usv_fusion::load_config_or_report(temp_path(), "fuzz_config", err);
  if (!cfg) {
    FUZZ_CHECK(!err.str().empty());  // a refusal always says why
    return 0;
  }
  FUZZ_CHECK(usv_fusion::validate(*cfg).empty());
  usv_fusion::FusionEngine engine(*cfg);  // must not throw: the loader validated it
  FUZZ_CHECK(!engine.initialised());
  return 0;
}
