# Every bench/bench_<name>.cpp is one Google Benchmark program.
file(GLOB _bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(_src ${_bench_sources})
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(${_name} ${_src})
  target_link_libraries(${_name} PRIVATE usv_fusion::engine usv_fusion::sim usv_fusion_warnings benchmark::benchmark)
  target_compile_definitions(${_name} PRIVATE USV_FUSION_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
