// A stand-in for the part of libfranka a torque controller touches (franka::Robot::control
// with a std::function<Torques(const RobotState&, Duration)> callback), with our simulator
// as the robot. The loop is libfranka's: read the state, call the callback, apply the
// torques, wait for the next 1 kHz tick. Names follow libfranka; nothing of it is copied.
#ifndef IMPEDANCE_EXAMPLES_FRANKA_LIKE_HPP
#define IMPEDANCE_EXAMPLES_FRANKA_LIKE_HPP

#include <time.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "impedance.hpp"

namespace franka_like {

constexpr std::size_t kJoints = 7;

/// The robot's state at one tick (the fields of franka::RobotState a controller reads).
struct RobotState {
  std::array<double, kJoints> q{};         // joint positions [rad]
  std::array<double, kJoints> dq{};        // joint velocities [rad/s]
  std::array<double, 6> O_F_ext_hat_K{};   // external wrench, base axes [N, N·m]
  double time = 0.0;                       // [s] since the start of control
};

/// Time since the last tick (franka::Duration).
struct Duration {
  double seconds = 0.0;
  double toSec() const { return seconds; }
};

/// Commanded joint torques (franka::Torques).
struct Torques {
  std::array<double, kJoints> tau_J{};
  bool motion_finished = false;
};

using TorqueCallback = std::function<Torques(const RobotState &, Duration)>;

/// What the loop measured.
struct LoopReport {
  std::vector<double> callback_us;  // duration of every callback [µs]
  long missed_deadlines = 0;        // ticks whose period had passed before the loop got there
  long ticks = 0;
};

inline double now_seconds() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// Our simulator in the robot's place.
class Robot {
 public:
  explicit Robot(impedance::Sim sim) : sim_(std::move(sim)) {}

  /// Run `callback` at the simulator's period until it finishes or `max_seconds` pass: paced
  /// by CLOCK_MONOTONIC (absolute sleeps, like the robot's 1 kHz clock), or as fast as
  /// possible. The callback's duration is measured around the call.
  LoopReport control(const TorqueCallback &callback, bool paced, double max_seconds) {
    LoopReport report;
    const double dt = sim_.dt();
    const long ticks = static_cast<long>(max_seconds / dt + 0.5);
    report.callback_us.reserve(static_cast<std::size_t>(ticks));
    RobotState state;
    ImpWrench wrench{};
    timespec next{};
    clock_gettime(CLOCK_MONOTONIC, &next);
    const long period_ns = static_cast<long>(dt * 1e9 + 0.5);
    for (long k = 0; k < ticks; ++k) {
      if (paced) {
        next.tv_nsec += period_ns;
        while (next.tv_nsec >= 1000000000L) {
          next.tv_nsec -= 1000000000L;
          ++next.tv_sec;
        }
        timespec now{};
        clock_gettime(CLOCK_MONOTONIC, &now);
        if (now.tv_sec > next.tv_sec || (now.tv_sec == next.tv_sec && now.tv_nsec > next.tv_nsec)) {
          ++report.missed_deadlines;  // the previous tick overran this one's start
          next = now;
        } else {
          clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
        }
      }
      sim_.read_state(state.q, state.dq, &wrench);
      for (int i = 0; i < 3; ++i) {
        state.O_F_ext_hat_K[i] = wrench.force[i];
        state.O_F_ext_hat_K[i + 3] = wrench.torque[i];
      }
      state.time = sim_.time();
      const double t0 = now_seconds();
      const Torques torques = callback(state, Duration{dt});
      report.callback_us.push_back(1e6 * (now_seconds() - t0));
      sim_.set_torques(torques.tau_J);
      sim_.step();
      ++report.ticks;
      if (torques.motion_finished) break;
    }
    return report;
  }

  impedance::Sim &sim() { return sim_; }

 private:
  impedance::Sim sim_;
};

}  // namespace franka_like

#endif
