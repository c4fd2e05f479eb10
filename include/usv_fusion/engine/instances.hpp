#pragma once
// The filters and engines the project's own programs use, as explicit instantiation declarations
// when USV_FUSION_EXTERN_INSTANCES is defined; src/engine_instances.cpp defines them once.
// The project's instrumented builds use it (CMake option USV_FUSION_EXTERN_TEMPLATES, on with
// USV_FUSION_SANITIZE or USV_FUSION_COVERAGE): every test and example otherwise compiled the same
// UKF and engine members again, which was most of their build time. The engine's entry points
// (push, state, state_at) are defined out of the class, so they are not inline and a program does
// not instantiate them. Release builds and users of the header-only library never define the
// macro, and this header then declares nothing.
#include "usv_fusion/engine/fusion_engine.hpp"

#if defined(USV_FUSION_EXTERN_INSTANCES)
#include "usv_fusion/filter/ekf.hpp"
#define USV_FUSION_INSTANCE_LIST(X)                          \
  X(class Ukf<UsvModel<double>>)                             \
  X(class Ukf<UsvBiasModel<double>>)                         \
  X(class Ukf<UsvGpsErrorModel<double>>)                     \
  X(class Ekf<UsvModel<double>>)                             \
  X(class Ekf<UsvGpsErrorModel<double>>)                     \
  X(class BasicFusionEngine<Ukf<UsvModel<double>>>)          \
  X(class BasicFusionEngine<Ukf<UsvBiasModel<double>>>)      \
  X(class BasicFusionEngine<Ukf<UsvGpsErrorModel<double>>>)  \
  X(class BasicFusionEngine<Ekf<UsvGpsErrorModel<double>>>)
namespace usv_fusion {
#define USV_FUSION_EXTERN(decl) extern template decl;
USV_FUSION_INSTANCE_LIST(USV_FUSION_EXTERN)
#undef USV_FUSION_EXTERN
}  // namespace usv_fusion
#endif
