// Runs a fuzz target's LLVMFuzzerTestOneInput once on every file named on the command line or
// found (recursively) in a directory named there: the checked-in regression inputs and the test
// data, in ctest, without libFuzzer (and under ASan/UBSan in scripts/sanitize.sh's build).
// A missing directory is skipped with a note (e.g. ../shared/data/nmea/ on a bare clone).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  std::vector<fs::path> files;
  for (int i = 1; i < argc; ++i) {
    const fs::path p(argv[i]);
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      for (const auto& e : fs::recursive_directory_iterator(p))
        if (e.is_regular_file()) files.push_back(e.path());
    } else if (fs::is_regular_file(p, ec)) {
      files.push_back(p);
    } else {
      std::printf("run_inputs: %s: not found, skipped\n", argv[i]);
    }
  }
  std::sort(files.begin(), files.end());
  std::size_t bytes = 0;
  for (const fs::path& f : files) {
    std::ifstream in(f, std::ios::binary);
    const std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in && !in.eof()) {
      std::fprintf(stderr, "run_inputs: cannot read %s\n", f.c_str());
      return 1;
    }
    std::fprintf(stderr, "run_inputs: %s (%zu bytes)\n", f.c_str(), s.size());
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
    bytes += s.size();
  }
  std::printf("run_inputs: %zu inputs, %zu bytes, all passed\n", files.size(), bytes);
  return 0;
}
