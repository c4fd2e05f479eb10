# Every examples/<name>.cpp is one program <name>. They read YAML configurations (yaml-cpp).
if(NOT yaml-cpp_FOUND)
  message(FATAL_ERROR "the example programs need yaml-cpp (Debian: libyaml-cpp-dev); or configure with -DUSV_FUSION_BUILD_EXAMPLES=OFF")
endif()
file(GLOB _example_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(_src ${_example_sources})
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(${_name} ${_src})
  target_link_libraries(${_name} PRIVATE usv_fusion::engine usv_fusion::sim usv_fusion_warnings Threads::Threads)
  target_compile_definitions(${_name} PRIVATE USV_FUSION_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${_name} PRIVATE yaml-cpp)
  install(TARGETS ${_name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT programs)
endforeach()

install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/plot_results.py DESTINATION ${CMAKE_INSTALL_DATADIR}/usv_fusion/scripts
        COMPONENT programs)
