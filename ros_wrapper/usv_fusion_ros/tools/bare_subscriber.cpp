// The floor under the node's CPU (README: "Real time and CPU"): a subscriber to imu/data whose
// callback does nothing, run inline in roscpp's network thread as the node's are
// (InlineCallbackQueue). Its CPU is what roscpp's reception of the messages costs by itself.
// Usage: bare_subscriber [--duration S] [--warmup S] [--udp]   (beside measure_realtime.sh)
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>

#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <mutex>
#include <string>

#include "usv_fusion_ros/inline_callback_queue.hpp"

namespace {
unsigned long g_received = 0;
void on_imu(const sensor_msgs::Imu::ConstPtr&) { ++g_received; }
double process_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}
}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "bare_subscriber", ros::init_options::AnonymousName);
  double duration = 30.0, warmup = 5.0;
  bool udp = false;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if ((k == "--duration" || k == "--warmup") && i + 1 < argc) (k == "--duration" ? duration : warmup) = std::atof(argv[++i]);
    else if (k == "--udp") udp = true;
    else {
      std::fprintf(stderr, "usage: bare_subscriber [--duration S] [--warmup S] [--udp]\n");
      return 2;
    }
  }
  ros::NodeHandle nh;
  std::recursive_mutex mutex;
  usv_fusion_ros::InlineCallbackQueue queue(mutex);
  nh.setCallbackQueue(&queue);
  const auto hints = udp ? ros::TransportHints().udp() : ros::TransportHints().tcpNoDelay();
  ros::Subscriber sub = nh.subscribe("imu/data", 10, on_imu, hints);
  ros::WallDuration(warmup).sleep();
  const double c0 = process_cpu_s();
  const unsigned long n0 = g_received;
  ros::WallDuration(duration).sleep();
  const double cpu = process_cpu_s() - c0;
  std::printf("bare_subscriber (%s, empty inline callback): %lu Imu in %.0f s, %.3f s of CPU = %.2f %% of one core\n",
              udp ? "UDPROS" : "TCPROS", g_received - n0, duration, cpu, 100.0 * cpu / duration);
  return 0;
}
