# usv_fusion::sim: the sea and its sensors (sim/), the scoring and the Monte Carlo (eval/). Header
# only, an include root of its own, installed by the "sim" component.
add_library(usv_fusion_sim INTERFACE)
add_library(usv_fusion::sim ALIAS usv_fusion_sim)
target_include_directories(usv_fusion_sim INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(usv_fusion_sim INTERFACE usv_fusion Threads::Threads)
set_target_properties(usv_fusion_sim PROPERTIES EXPORT_NAME sim)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT sim)
