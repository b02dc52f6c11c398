// Stand-in for the part of ros2_control's ControllerInterface a torque controller uses:
// loaned state/command interfaces, update(time, period), the lifecycle callbacks.
#ifndef IMPEDANCE_STANDIN_CONTROLLER_INTERFACE_HPP
#define IMPEDANCE_STANDIN_CONTROLLER_INTERFACE_HPP

#include <string>
#include <vector>

namespace rclcpp {
class Time {};
class Duration {
 public:
  explicit Duration(double s) : s_(s) {}
  double seconds() const { return s_; }

 private:
  double s_;
};
}  // namespace rclcpp

namespace rclcpp_lifecycle {
class State {};
}  // namespace rclcpp_lifecycle

namespace hardware_interface {
class LoanedStateInterface {
 public:
  explicit LoanedStateInterface(const double *value) : value_(value) {}
  double get_value() const { return *value_; }

 private:
  const double *value_;
};
class LoanedCommandInterface {
 public:
  explicit LoanedCommandInterface(double *value) : value_(value) {}
  bool set_value(double v) {
    *value_ = v;
    return true;
  }

 private:
  double *value_;
};
}  // namespace hardware_interface

namespace controller_interface {

enum class return_type { OK, ERROR };
enum class interface_configuration_type { ALL, INDIVIDUAL, NONE };
struct InterfaceConfiguration {
  interface_configuration_type type;
  std::vector<std::string> names;
};
using CallbackReturn = return_type;

class ControllerInterface {
 public:
  virtual ~ControllerInterface() = default;
  virtual CallbackReturn on_init() = 0;
  virtual InterfaceConfiguration command_interface_configuration() const = 0;
  virtual InterfaceConfiguration state_interface_configuration() const = 0;
  virtual CallbackReturn on_activate(const rclcpp_lifecycle::State &) = 0;
  virtual return_type update(const rclcpp::Time &time, const rclcpp::Duration &period) = 0;

  // Filled by the controller manager in the order of the configurations.
  std::vector<hardware_interface::LoanedStateInterface> state_interfaces_;
  std::vector<hardware_interface::LoanedCommandInterface> command_interfaces_;
};

}  // namespace controller_interface

#endif
