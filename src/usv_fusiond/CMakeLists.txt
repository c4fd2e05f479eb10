# usv_fusiond: the on-board daemon (serial sensors, the paper's five prioritised tasks, the TCP
# control server). A thin front end: parsing, fusion and output formats are the library's.
find_package(Boost 1.66 REQUIRED)          # Asio and Lockfree (header-only)
find_package(CLI11 QUIET CONFIG)
find_package(nlohmann_json 3 REQUIRED)
if(NOT yaml-cpp_FOUND)
  message(FATAL_ERROR "usv_fusiond needs yaml-cpp (Debian: libyaml-cpp-dev)")
endif()

# Its headers sit beside its sources and are included as "usv_fusiond/<name>.hpp" (from src/).
add_executable(usv_fusiond main.cpp acquisition.cpp control_server.cpp record_task.cpp status.cpp tasks.cpp)
target_include_directories(usv_fusiond PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(usv_fusiond PRIVATE usv_fusion::engine usv_fusion_warnings Boost::boost
                      nlohmann_json::nlohmann_json yaml-cpp Threads::Threads)
if(TARGET CLI11::CLI11)
  target_link_libraries(usv_fusiond PRIVATE CLI11::CLI11)
endif()
target_compile_definitions(usv_fusiond PRIVATE USV_FUSION_VERSION="${PROJECT_VERSION}"
                           BOOST_ASIO_NO_DEPRECATED)
install(TARGETS usv_fusiond RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT programs)
install(FILES usv_fusiond.service DESTINATION ${CMAKE_INSTALL_DATADIR}/usv_fusion/systemd COMPONENT programs)
