#pragma once
// A program's last line of defence: an exception that nothing else caught (std::bad_alloc, a
// library's logic error) ends the program with exit status 1 (exit_codes.hpp) and its message on
// standard error, not with std::terminate's abort.
//   int main(int argc, char** argv) { return usv_fusion::program::guarded_main("fuse_log", argc, argv, program_main); }
#include <cstdio>
#include <exception>

#include "usv_fusion/program/exit_codes.hpp"

namespace usv_fusion::program {

template <class Main> int guarded_main(const char* program, int argc, char** argv, Main&& main_body) noexcept {
  try {
    return main_body(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: internal error: %s\n", program, e.what());
  } catch (...) {
    std::fprintf(stderr, "%s: internal error: an exception that is not a std::exception\n", program);
  }
  return kExitFailure;
}

}  // namespace usv_fusion::program
