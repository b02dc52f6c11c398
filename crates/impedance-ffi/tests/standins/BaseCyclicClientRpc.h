// Stand-in for Kinova Kortex's BaseCyclic client (1 kHz low-level Refresh) over our
// simulator. Positions in degrees and velocities in deg/s, as Kortex reports them.
#ifndef IMPEDANCE_STANDIN_KORTEX_H
#define IMPEDANCE_STANDIN_KORTEX_H

#include <cmath>
#include <vector>

#include "standin_robot.hpp"

namespace Kinova {
namespace Api {
namespace BaseCyclic {

struct ActuatorFeedback {
  double position_deg = 0, velocity_deg = 0, torque = 0;
  double position() const { return position_deg; }
  double velocity() const { return velocity_deg; }
};
struct ActuatorCommand {
  double position_deg = 0, torque_joint = 0;
  void set_position(double p) { position_deg = p; }
  void set_torque_joint(double t) { torque_joint = t; }
};
struct Feedback {
  std::vector<ActuatorFeedback> act;
  int actuators_size() const { return static_cast<int>(act.size()); }
  const ActuatorFeedback &actuators(int i) const { return act[static_cast<std::size_t>(i)]; }
};
struct Command {
  std::vector<ActuatorCommand> act = std::vector<ActuatorCommand>(7);
  ActuatorCommand *mutable_actuators(int i) { return &act[static_cast<std::size_t>(i)]; }
};

class BaseCyclicClient {
 public:
  BaseCyclicClient()
      : robot_("kinova_gen3.urdf",
               {0.0, 0.2618, 3.1416, -2.2689, 0.0, 0.9599, 1.5708}, 1e-3) {}
  Feedback RefreshFeedback() const {
    Feedback f;
    for (std::size_t i = 0; i < robot_.q.size(); ++i) {
      f.act.push_back({robot_.q[i] * 180.0 / M_PI, robot_.qd[i] * 180.0 / M_PI, 0.0});
    }
    return f;
  }
  /// One 1 kHz cycle: apply the command's torques, return the new feedback.
  Feedback Refresh(const Command &c) {
    double tau[7];
    for (int i = 0; i < 7; ++i) tau[i] = c.act[static_cast<std::size_t>(i)].torque_joint;
    robot_.cycle(tau);
    return RefreshFeedback();
  }
  long cycles() const { return robot_.count; }

 private:
  standin::SimRobot robot_;
};

}  // namespace BaseCyclic
}  // namespace Api
}  // namespace Kinova

#endif
