#pragma once
// The filters and engines that usv_fusion::engine compiles once (src/engine/). A program that
// links that target gets USV_FUSION_EXTERN_INSTANCES, and these explicit instantiation
// declarations keep it from compiling the engine again: a program that runs a FusionEngine then
// compiles in seconds instead of a minute. The engine's entry points (push, state, state_at) are
// defined out of the class so that they are not inline and a program does not instantiate them.
// Without the macro (the header-only target usv_fusion::usv_fusion) this header declares nothing.
#include "usv_fusion/engine/fusion_engine.hpp"
#include "usv_fusion/filter/ekf.hpp"

// One list per translation unit of src/engine/, so that they compile in parallel.
#define USV_FUSION_PRODUCT_INSTANCES(X) \
  X(class Ukf<UsvGpsErrorModel<double>>) X(class BasicFusionEngine<Ukf<UsvGpsErrorModel<double>>>)
#define USV_FUSION_BIAS_INSTANCES(X) \
  X(class Ukf<UsvBiasModel<double>>) X(class BasicFusionEngine<Ukf<UsvBiasModel<double>>>)
#define USV_FUSION_PAPER_INSTANCES(X) \
  X(class Ukf<UsvModel<double>>) X(class BasicFusionEngine<Ukf<UsvModel<double>>>)
#define USV_FUSION_EKF_INSTANCES(X)                                    \
  X(class Ekf<UsvModel<double>>) X(class Ekf<UsvGpsErrorModel<double>>) \
  X(class BasicFusionEngine<Ekf<UsvGpsErrorModel<double>>>)

#if defined(USV_FUSION_EXTERN_INSTANCES)
namespace usv_fusion {
#define USV_FUSION_EXTERN(decl) extern template decl;
USV_FUSION_PRODUCT_INSTANCES(USV_FUSION_EXTERN)
USV_FUSION_BIAS_INSTANCES(USV_FUSION_EXTERN)
USV_FUSION_PAPER_INSTANCES(USV_FUSION_EXTERN)
USV_FUSION_EKF_INSTANCES(USV_FUSION_EXTERN)
#undef USV_FUSION_EXTERN
}  // namespace usv_fusion
#endif
