#include <usv_fusion/core/angles.hpp>
#include <cstdio>
int main() {
  const double h = usv_fusion::yaw_to_heading_deg(usv_fusion::heading_deg_to_yaw(123.0));
  std::printf("heading round trip %.9f\n", h);
  return (h > 122.999999 && h < 123.000001) ? 0 : 1;
}
