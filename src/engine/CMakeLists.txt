# usv_fusion::engine: the filters and engines of engine/instances.hpp compiled once, one
# translation unit per model. Linking it defines USV_FUSION_EXTERN_INSTANCES for the program, which
# then compiles none of them. Position-independent, so that it may go into a shared library.
add_library(usv_fusion_engine STATIC product_engine.cpp bias_engine.cpp paper_engine.cpp ekf_engine.cpp)
add_library(usv_fusion::engine ALIAS usv_fusion_engine)
target_link_libraries(usv_fusion_engine PUBLIC usv_fusion PRIVATE $<BUILD_INTERFACE:usv_fusion_warnings>)
target_compile_definitions(usv_fusion_engine PUBLIC USV_FUSION_EXTERN_INSTANCES=1)
set_target_properties(usv_fusion_engine PROPERTIES EXPORT_NAME engine POSITION_INDEPENDENT_CODE ON
                      OUTPUT_NAME usv_fusion_engine)
# An instrumented engine needs its runtime in every program that links it, in this tree or from
# an installed one (the install_consumer test links the sanitizer build's engine).
if(USV_FUSION_SANITIZE)
  target_link_options(usv_fusion_engine INTERFACE -fsanitize=address,undefined)
endif()
if(USV_FUSION_COVERAGE)
  target_link_options(usv_fusion_engine INTERFACE --coverage)
endif()
