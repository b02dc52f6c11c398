// Stand-in for ur_rtde's RTDEControlInterface (500 Hz directTorque) over our simulator.
#ifndef IMPEDANCE_STANDIN_UR_RTDE_CONTROL_H
#define IMPEDANCE_STANDIN_UR_RTDE_CONTROL_H

#include <chrono>
#include <string>
#include <vector>

#include "../standin_robot.hpp"

namespace ur_rtde {

namespace detail {
inline standin::SimRobot &robot() {
  static standin::SimRobot r("ur5.urdf", {0.0, -1.571, 1.571, -1.571, -1.571, 0.0}, 2e-3);
  return r;
}
}  // namespace detail

class RTDEControlInterface {
 public:
  explicit RTDEControlInterface(const std::string & /*ip*/, double /*frequency*/ = 500.0) {}
  bool isConnected() const { return detail::robot().count < standin::ticks(); }
  std::chrono::steady_clock::time_point initPeriod() { return std::chrono::steady_clock::now(); }
  void waitPeriod(const std::chrono::steady_clock::time_point &) {}
  bool directTorque(const std::vector<double> &torque, bool /*friction_comp*/ = false) {
    detail::robot().cycle(torque.data());
    return true;
  }
  void stopScript() {}
};

}  // namespace ur_rtde

#endif
