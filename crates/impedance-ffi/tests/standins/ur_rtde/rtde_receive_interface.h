// Stand-in for ur_rtde's RTDEReceiveInterface over our simulator.
#ifndef IMPEDANCE_STANDIN_UR_RTDE_RECEIVE_H
#define IMPEDANCE_STANDIN_UR_RTDE_RECEIVE_H

#include <string>
#include <vector>

#include "rtde_control_interface.h"

namespace ur_rtde {

class RTDEReceiveInterface {
 public:
  explicit RTDEReceiveInterface(const std::string & /*ip*/, double /*frequency*/ = 500.0) {}
  std::vector<double> getActualQ() const { return detail::robot().q; }
  std::vector<double> getActualQd() const { return detail::robot().qd; }
};

}  // namespace ur_rtde

#endif
