// The stand-in controller manager: builds the controller named by IMPEDANCE_CONTROLLER,
// loans it the simulated Panda's position/velocity state and effort commands in the order
// it asks for, and calls update() at 1 kHz for the stand-in's ticks.
#include <cstdio>
#include <memory>
#include <vector>

#include "controller_interface/controller_interface.hpp"
#include "standin_robot.hpp"

std::unique_ptr<controller_interface::ControllerInterface> make_controller();

int main() try {
  standin::SimRobot robot("franka_panda.urdf", {0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785},
                          1e-3);
  auto controller = make_controller();
  if (controller->on_init() != controller_interface::return_type::OK) return 1;
  const auto states = controller->state_interface_configuration();
  const auto commands = controller->command_interface_configuration();
  const std::size_t nv = robot.q.size();
  if (states.names.size() != 2 * nv || commands.names.size() != nv) {
    std::fprintf(stderr, "expected %zu positions, velocities and efforts\n", nv);
    return 1;
  }
  std::vector<double> effort(nv, 0.0);
  for (std::size_t i = 0; i < nv; ++i) controller->state_interfaces_.emplace_back(&robot.q[i]);
  for (std::size_t i = 0; i < nv; ++i) controller->state_interfaces_.emplace_back(&robot.qd[i]);
  for (std::size_t i = 0; i < nv; ++i) controller->command_interfaces_.emplace_back(&effort[i]);
  if (controller->on_activate(rclcpp_lifecycle::State{}) != controller_interface::return_type::OK)
    return 1;
  for (long k = 0; k < standin::ticks(); ++k) {
    if (controller->update(rclcpp::Time{}, rclcpp::Duration(1e-3)) !=
        controller_interface::return_type::OK) {
      std::fprintf(stderr, "update failed at tick %ld\n", k);
      return 1;
    }
    robot.cycle(effort.data());
  }
  std::printf("ros2_control stand-in: %ld updates\n", robot.count);
  return 0;
} catch (const std::exception &e) {
  std::fprintf(stderr, "%s\n", e.what());
  return 1;
}
