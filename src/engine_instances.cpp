// The explicit instantiations that include/usv_fusion/engine/instances.hpp declares, compiled once
// for the project's instrumented builds (CMake option USV_FUSION_EXTERN_TEMPLATES).
#include "usv_fusion/engine/instances.hpp"

#ifdef USV_FUSION_INSTANCE_LIST
namespace usv_fusion {
#define USV_FUSION_DEFINE(decl) template decl;
USV_FUSION_INSTANCE_LIST(USV_FUSION_DEFINE)
#undef USV_FUSION_DEFINE
}  // namespace usv_fusion
#endif
