// fuse_log: replay a sensor log through FusionEngine and write the fused track as CSV.
//   fuse_log --input LOG --output CSV [--config YAML] [--rate HZ] [--lenient] [--threads N]
//            [--format auto|usv|nmea|stamped] [--baud BAUD | --sentence-rate HZ]
// The formats are those of replay/log_format.hpp (docs/logs.md); usv, the default, is
// "<t> <source> <sentence>".
// Corrupt lines are counted and skipped; a summary of the counts goes to standard error.
// With --threads 2 (the default on a machine with two cores or more) the log is read and decoded
// on a second thread ahead of the engine (replay/pipeline.hpp); the CSV and the summary are the same.
// The CSV is written to CSV.tmp.<pid> and renamed over CSV when complete, so a failed run leaves
// CSV as it was. Exit status (program/exit_codes.hpp):
//   0  the log was read to its end and the CSV written;
//   1  the log cannot be read, or the CSV cannot be written (path and reason on standard error);
//   2  usage or configuration error, or an output that is the input (the log is never overwritten).
#include <CLI/CLI.hpp>

#include <cerrno>
#include <fstream>
#include <iostream>
#include <string>
#include <thread>

#include "usv_fusion/engine.hpp"
#include "usv_fusion/engine/config/engine_config.hpp"
#include "usv_fusion/engine/config/yaml.hpp"
#include "usv_fusion/output/csv.hpp"
#include "usv_fusion/output/summary.hpp"
#include "usv_fusion/program/cli.hpp"
#include "usv_fusion/program/exit_codes.hpp"
#include "usv_fusion/program/guarded_main.hpp"
#include "usv_fusion/program/output_file.hpp"
#include "usv_fusion/replay/replay.hpp"

using namespace usv_fusion;

static int program_main(int argc, char** argv) {
  program::prepare_signals_for_output();
  CLI::App app{"Replay a timestamped sensor log through the usv_fusion UKF and write the fused track as CSV"};
  std::string input, output, config_path;
  double rate = 10.0;
  bool lenient = false;
  int threads = std::thread::hardware_concurrency() >= 2 ? 2 : 1;
  std::string format = "usv";
  LogReadOptions read;
  app.add_option("--input", input, "sensor log (see --format)")->required();
  app.add_option("--output", output, "CSV file to write (replaced only when complete)")->required();
  app.add_option("--config", config_path, "engine configuration (YAML)");
  app.add_option("--rate", rate, "output rate [Hz]")->check(program::number_in(kMinReplayRateHz, kMaxReplayRateHz, "Hz"));
  app.add_flag("--lenient", lenient, "accept sentences without a checksum");
  app.add_option("--threads", threads, "1: read, decode and fuse on one thread; 2: read and decode on a second")
      ->check(CLI::Range(1, 2));
  app.add_option("--format", format,
                 "usv: <t> <source> <sentence>; nmea: raw sentences, times from their UTC; stamped: "
                 "<ISO-8601 or Unix time> [<source>] <sentence>; auto: from the first line")
      ->check(CLI::IsMember({"auto", "usv", "nmea", "stamped"}));
  auto* baud = app.add_option("--baud", read.nmea.baud, "nmea: the line's baud rate, for times where there is no UTC")
                   ->check(program::number_in(300, 1e7, "baud"));
  app.add_option("--sentence-rate", read.nmea.sentence_rate_hz, "nmea: sentences per second where there is no UTC")
      ->check(program::number_in(1e-3, 1e5, "Hz"))
      ->excludes(baud);
  if (const auto rc = program::parse_command_line(app, argc, argv)) return *rc;

  EngineConfig config;
  if (auto c = load_config_or_report(config_path, "fuse_log", std::cerr)) {
    config = *c;
  } else {
    return program::kExitUsage;
  }
  if (const int err = program::input_error(input)) {
    std::cerr << "fuse_log: " << program::read_error(input, err) << "\n";
    return program::kExitFailure;
  }
  if (program::same_regular_file(input, output)) {
    std::cerr << "fuse_log: the output '" << output << "' is the input '" << input << "': refusing to overwrite the log\n";
    return program::kExitUsage;
  }
  std::ifstream in(input, std::ios::binary);
  if (!in) {
    std::cerr << "fuse_log: " << program::read_error(input, errno) << "\n";
    return program::kExitFailure;
  }
  try {
    program::OutputFile out(output);
    FusionEngine engine(config);
    nmea::DecodeOptions options;
    options.lenient_checksum = lenient;
    read.format = *parse_log_format(format);
    read.nmea.lenient_checksum = lenient;
    Replay<FusionEngine> replay(engine, rate, options);
    NavCsvWriter csv(out.stream());
    auto on_state = [&](const NavState& s) {
      csv.write(s);
      if (out.error()) throw program::Error(program::write_error(output, out.error()));  // stop at the first failed write
    };
    replay.feed_log(in, on_state, threads, read);
    if (replay.read_error()) {
      std::cerr << "fuse_log: cannot read '" << input << "': " << replay.read_error().message() << "\n";
      return program::kExitFailure;  // `out` is abandoned: the CSV keeps its old contents
    }
    replay.finish(on_state);
    out.commit();
    write_summary(std::cerr, replay, engine, csv.refused());
  } catch (const std::exception& e) {
    std::cerr << "fuse_log: " << e.what() << "\n";
    return program::kExitFailure;
  }
  return program::kExitOk;
}

int main(int argc, char** argv) { return usv_fusion::program::guarded_main("fuse_log", argc, argv, program_main); }
