// fuse_log: replay a timestamped sensor log through FusionEngine and write the fused track as CSV.
//   fuse_log --input LOG --output CSV [--config YAML] [--rate HZ]
// Corrupt lines are counted and skipped; a summary of the counts goes to standard error.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>

#include "usv_fusion/engine/config.hpp"
#include "usv_fusion/output/csv.hpp"
#include "usv_fusion/engine.hpp"
#include "usv_fusion/replay.hpp"
#include "usv_fusion/output/summary.hpp"
#include "usv_fusion/engine/config_yaml.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Replay a timestamped sensor log through the usv_fusion UKF and write the fused track as CSV"};
  std::string input, output, config_path;
  double rate = 10.0;
  bool lenient = false;
  app.add_option("--input", input, "timestamped sensor log (<t> <source> <sentence> per line)")->required();
  app.add_option("--output", output, "CSV file to write")->required();
  app.add_option("--config", config_path, "engine configuration (YAML)");
  app.add_option("--rate", rate, "output rate [Hz]")->check(CLI::PositiveNumber);
  app.add_flag("--lenient", lenient, "accept sentences without a checksum");
  CLI11_PARSE(app, argc, argv);

  usv_fusion::EngineConfig config;
  if (auto c = usv_fusion::load_config_or_report(config_path, "fuse_log", std::cerr)) {
    config = *c;
  } else {
    return 2;
  }
  std::ifstream in(input, std::ios::binary);
  if (!in) {
    std::cerr << "fuse_log: cannot read '" << input << "'\n";
    return 2;
  }
  std::ofstream out(output, std::ios::binary);
  if (!out) {
    std::cerr << "fuse_log: cannot write '" << output << "'\n";
    return 2;
  }
  try {
    usv_fusion::FusionEngine engine(config);
    usv_fusion::nmea::DecodeOptions options;
    options.lenient_checksum = lenient;
    usv_fusion::Replay<usv_fusion::FusionEngine> replay(engine, rate, options);
    usv_fusion::NavCsvWriter csv(out);
    auto on_state = [&](const usv_fusion::NavState& s) { csv.write(s); };
    replay.feed_log(in, on_state);
    replay.finish(on_state);
    out.flush();
    if (!out) {
      std::cerr << "fuse_log: writing '" << output << "' failed\n";
      return 2;
    }
    usv_fusion::write_summary(std::cerr, replay, engine);
  } catch (const std::exception& e) {
    std::cerr << "fuse_log: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
