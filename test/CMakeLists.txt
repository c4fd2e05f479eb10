find_package(GTest REQUIRED)
include(GoogleTest)
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib QUIET)

# Every test/<layer>/test_<name>.cpp is one GoogleTest program (so a test may replace operator
# new to count allocations without touching the others). The folders follow the library's layers;
# their shared helpers are in support/ (and in a layer's folder when only that layer uses them),
# included from test/ as "support/<name>.hpp".
file(GLOB _test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/test_*.cpp)
# What the tests share that is compiled once (support/*.cpp).
add_library(usv_fusion_test_support STATIC support/spd.cpp)
target_include_directories(usv_fusion_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(usv_fusion_test_support PUBLIC Eigen3::Eigen PRIVATE usv_fusion_warnings)
foreach(_src ${_test_sources})
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(${_name} ${_src})
  target_include_directories(${_name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${_name} PRIVATE usv_fusion::engine usv_fusion::sim usv_fusion_test_support
                        usv_fusion_warnings GTest::gtest GTest::gtest_main Threads::Threads)
  target_compile_definitions(${_name} PRIVATE
    USV_FUSION_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    USV_FUSION_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    USV_FUSION_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(GeographicLib_FOUND)
    target_link_libraries(${_name} PRIVATE ${GeographicLib_LIBRARIES})
    target_compile_definitions(${_name} PRIVATE USV_FUSION_HAVE_GEOGRAPHICLIB=1)
  endif()
  if(yaml-cpp_FOUND)
    target_link_libraries(${_name} PRIVATE yaml-cpp)
    target_compile_definitions(${_name} PRIVATE USV_FUSION_HAVE_YAML=1)
  endif()
  gtest_discover_tests(${_name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endforeach()

# Install this build into a scratch prefix, then configure, build and run a consumer against it.
add_test(NAME install_consumer
  COMMAND ${CMAKE_COMMAND}
    -DBINARY_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_work
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)

# Tests that run the example programs need them built first.
foreach(_pair "test_nmea_dump:nmea_dump" "test_fuse_log:fuse_log" "test_simulate_scenarios:simulate_scenarios"
              "test_at_sea_eval:at_sea_study" "test_at_sea_eval:fuse_log"
              "test_programs_fuse_log:fuse_log" "test_real_logs:fuse_log" "test_programs_simulate:simulate_scenarios"
              "test_programs_exit_codes:fuse_log" "test_programs_exit_codes:nmea_dump"
              "test_programs_exit_codes:simulate_scenarios" "test_programs_exit_codes:outage_study"
              "test_programs_exit_codes:at_sea_study")
  string(REPLACE ":" ";" _p ${_pair})
  list(GET _p 0 _t)
  list(GET _p 1 _e)
  if(TARGET ${_t} AND TARGET ${_e})
    add_dependencies(${_t} ${_e})
  endif()
endforeach()

# The on-board daemon's suites (test_daemon_*): its parsers live in src/, and the end-to-end and
# fault tests run the daemon, the emulator, the control client and fuse_log.
if(TARGET usv_fusiond)
  foreach(_src ${_test_sources})
    get_filename_component(_name ${_src} NAME_WE)
    if(_name MATCHES "^test_daemon_")
      target_include_directories(${_name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
      add_dependencies(${_name} usv_fusiond)
      foreach(_e sensor_emulator control_client fuse_log)
        if(TARGET ${_e})
          add_dependencies(${_name} ${_e})
        endif()
      endforeach()
    endif()
  endforeach()
endif()
