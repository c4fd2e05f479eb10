// usv_fusion::engine: the ekf instances of engine/instances.hpp, compiled once.
#include "usv_fusion/engine/instances.hpp"

namespace usv_fusion {
#define USV_FUSION_DEFINE(decl) template decl;
USV_FUSION_EKF_INSTANCES(USV_FUSION_DEFINE)
#undef USV_FUSION_DEFINE
}  // namespace usv_fusion
