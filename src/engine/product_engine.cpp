// usv_fusion::engine: the product instances of engine/instances.hpp, compiled once.
#include "usv_fusion/engine/instances.hpp"

namespace usv_fusion {
#define USV_FUSION_DEFINE(decl) template decl;
USV_FUSION_PRODUCT_INSTANCES(USV_FUSION_DEFINE)
#undef USV_FUSION_DEFINE
}  // namespace usv_fusion
