# Fuzz targets: each fuzz_<name>.cpp defines LLVMFuzzerTestOneInput.
#  - With the tests: fuzz_<name>_inputs, the target linked with run_inputs.cpp. ctest runs it on
#    the checked-in regression inputs (regressions/<name>/) and the test data, so every input a
#    fuzzer ever broke stays a test (scripts/sanitize.sh runs these under ASan/UBSan too).
#  - With USV_FUSION_BUILD_FUZZERS=ON and clang: fuzz_<name>, the libFuzzer program
#    (-fsanitize=fuzzer,address,undefined) that scripts/fuzz.sh runs.
set(_fuzz_targets nmea log replay config)
list(APPEND _fuzz_targets control)

set(_shared_nmea ${PROJECT_SOURCE_DIR}/../shared/data/nmea)
set(_shared_real ${PROJECT_SOURCE_DIR}/../shared/data/real)
set(_regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions)
set(_inputs_nmea ${_regressions}/nmea ${PROJECT_SOURCE_DIR}/test/data/input ${_shared_nmea})
set(_inputs_log ${_regressions}/log ${PROJECT_SOURCE_DIR}/test/data/input ${_shared_nmea}
    ${_shared_real}/bundg_zeus_9.log ${_shared_real}/furuno-130842-figure8-fast.nmea)
set(_inputs_replay ${_regressions}/replay ${PROJECT_SOURCE_DIR}/test/data/input ${CMAKE_CURRENT_SOURCE_DIR}/seeds)
set(_inputs_config ${_regressions}/config ${PROJECT_SOURCE_DIR}/config)
set(_inputs_control ${_regressions}/control ${CMAKE_CURRENT_SOURCE_DIR}/seeds/control)

function(usv_fuzz_link target name)
  target_link_libraries(${target} PRIVATE usv_fusion::usv_fusion)
  if(name STREQUAL "config")
    target_link_libraries(${target} PRIVATE yaml-cpp)
  elseif(name STREQUAL "control")
    target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  endif()
endfunction()

# The sanitizers beside libFuzzer: ASan + UBSan by default (what CI runs); "none" for a long run at
# several times the speed (scripts/fuzz.sh --fast), its corpus then replayed under ASan + UBSan.
set(USV_FUSION_FUZZ_SANITIZERS "address,undefined" CACHE STRING "Sanitizers of the libFuzzer targets (none: libFuzzer only)")
set(_fuzz_sanitize fuzzer)
if(NOT USV_FUSION_FUZZ_SANITIZERS STREQUAL "none")
  string(APPEND _fuzz_sanitize ",${USV_FUSION_FUZZ_SANITIZERS}")
endif()

foreach(_name ${_fuzz_targets})
  if(_name STREQUAL "config" AND NOT yaml-cpp_FOUND)
    continue()
  endif()
  set(_src ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${_name}.cpp)
  if(USV_FUSION_BUILD_TESTS)
    add_executable(fuzz_${_name}_inputs ${_src} run_inputs.cpp)
    usv_fuzz_link(fuzz_${_name}_inputs ${_name})
    # The regression runners link the compiled engine; the libFuzzer programs below compile it
    # themselves, so that it is instrumented for coverage.
    target_link_libraries(fuzz_${_name}_inputs PRIVATE usv_fusion::engine usv_fusion_warnings)
    add_test(NAME fuzz_${_name}_inputs COMMAND fuzz_${_name}_inputs ${_inputs_${_name}})
  endif()
  if(USV_FUSION_BUILD_FUZZERS)
    if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
      message(FATAL_ERROR "USV_FUSION_BUILD_FUZZERS needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
    endif()
    add_executable(fuzz_${_name} ${_src})
    usv_fuzz_link(fuzz_${_name} ${_name})
    target_compile_options(fuzz_${_name} PRIVATE -fsanitize=${_fuzz_sanitize} -fno-sanitize-recover=all -g -O2)
    target_link_options(fuzz_${_name} PRIVATE -fsanitize=${_fuzz_sanitize})
  endif()
endforeach()
