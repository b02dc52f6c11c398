// The simulated robot behind every stand-in: a URDF from urdf/ on a fixed base.
#ifndef IMPEDANCE_STANDIN_ROBOT_HPP
#define IMPEDANCE_STANDIN_ROBOT_HPP

#include <cstdlib>
#include <string>
#include <vector>

#include "impedance.hpp"

#ifndef IMPEDANCE_URDF_DIR
#define IMPEDANCE_URDF_DIR "urdf"
#endif

namespace standin {

inline long ticks() {
  const char *s = std::getenv("IMPEDANCE_STANDIN_TICKS");
  return s ? std::atol(s) : 2000;
}

/// `urdf` (a file of urdf/) at `q0`, stepped every `dt` [s].
struct SimRobot {
  SimRobot(const char *urdf, std::vector<double> q0, double dt)
      : sim(impedance::Sim::robot(std::string(IMPEDANCE_URDF_DIR) + "/" + urdf, q0, dt)),
        q(q0.size()),
        qd(q0.size()) {
    sim.read_state(q, qd, &wrench);
  }
  /// Apply `tau` for one period and read the new state.
  void cycle(const double *tau) {
    sim.set_torques(impedance::Span<const double>(tau, q.size()));
    sim.step();
    sim.read_state(q, qd, &wrench);
    ++count;
  }
  impedance::Sim sim;
  std::vector<double> q, qd;
  ImpWrench wrench{};
  long count = 0;
};

}  // namespace standin

#endif
