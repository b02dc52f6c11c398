// Stand-in for libfranka's franka::Robot::control(torque callback) over our simulator.
#ifndef IMPEDANCE_STANDIN_FRANKA_ROBOT_H
#define IMPEDANCE_STANDIN_FRANKA_ROBOT_H

#include <array>
#include <functional>
#include <string>

#include "../standin_robot.hpp"

namespace franka {

struct RobotState {
  std::array<double, 7> q{};
  std::array<double, 7> dq{};
  std::array<double, 6> O_F_ext_hat_K{};  // base axes [N, N·m]
};

class Duration {
 public:
  explicit Duration(double s = 0.0) : s_(s) {}
  double toSec() const { return s_; }

 private:
  double s_;
};

struct Torques {
  Torques(const std::array<double, 7> &tau) : tau_J(tau) {}  // NOLINT: implicit as libfranka's
  std::array<double, 7> tau_J{};
  bool motion_finished = false;
};

inline Torques MotionFinished(Torques t) {
  t.motion_finished = true;
  return t;
}

class Robot {
 public:
  explicit Robot(const std::string & /*address*/)
      : robot_("franka_panda.urdf", {0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785}, 1e-3) {}
  RobotState readOnce() {
    RobotState s;
    for (int i = 0; i < 7; ++i) {
      s.q[i] = robot_.q[i];
      s.dq[i] = robot_.qd[i];
    }
    for (int i = 0; i < 3; ++i) {
      s.O_F_ext_hat_K[i] = robot_.wrench.force[i];
      s.O_F_ext_hat_K[i + 3] = robot_.wrench.torque[i];
    }
    return s;
  }
  void control(const std::function<Torques(const RobotState &, Duration)> &callback) {
    Duration period(0.0);  // libfranka passes 0 on the first call
    for (long k = 0; k < standin::ticks(); ++k) {
      const Torques t = callback(readOnce(), period);
      robot_.cycle(t.tau_J.data());
      period = Duration(1e-3);
      if (t.motion_finished) return;
    }
  }

 private:
  standin::SimRobot robot_;
};

}  // namespace franka

#endif
