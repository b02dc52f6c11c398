// Paper S0's kinova-wall task through the C++ wrapper (impedance.hpp): the same loop as
// kinova_wall.c, with RAII handles, spans and exceptions. Usage: kinova_wall URDF OUT SECONDS
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <vector>

#include "impedance.hpp"

int main(int argc, char **argv) try {
  if (argc != 4) return 2;
  auto model = impedance::Model::from_urdf_file(argv[1]);
  ImpWallTask task;
  auto sim = impedance::Sim::kinova_wall(&task);
  const std::size_t nv = model.nv();
  // The law by name; %.17g prints each double so that it reads back to the same bits.
  char params[256];
  std::snprintf(params, sizeof params, R"({"k_t": %.17g, "k_o": %.17g, "joint_damping": %.17g})",
                task.k_t, task.k_o, task.joint_damping);
  impedance::Cartesian law(model, params);
  impedance::Trajectory trajectory(task.home, task.goal, task.t_start, task.t_end);

  std::ofstream out(argv[3 - 1], std::ios::binary);
  std::vector<double> q(nv), qd(nv), tau(nv);
  impedance::State state{q, qd, {}};
  const long steps = static_cast<long>(std::atof(argv[3]) / task.dt + 0.5);
  double peak = 0.0;
  for (long k = 0; k < steps; ++k) {
    sim.read_state(q, qd, &state.wrench);
    law.update(state, trajectory.sample(sim.time()), task.dt, tau);
    out.write(reinterpret_cast<const char *>(tau.data()),
              static_cast<std::streamsize>(nv * sizeof(double)));
    sim.set_torques(tau);
    sim.step();
    peak = std::max(peak, sim.contact().first);
  }
  out.close();
  if (!out) {
    std::cerr << "could not write " << argv[2] << "\n";
    return 1;
  }
  std::printf("steps %ld peak_contact_force_n %.6f\n", steps, peak);
  return 0;
} catch (const impedance::Error &e) {
  std::cerr << e.what() << "\n";
  return 1;
}
