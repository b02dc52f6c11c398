/* Paper S0's kinova-wall task driven through the C ABI: the Gen3 loaded from its URDF, the
 * scenario's scene from the simulator handle, S0's law from the scenario's gains. Writes
 * every commanded torque (native doubles) to the output file.
 * Usage: kinova_wall URDF OUT SECONDS */
#include <stdlib.h>
#include <string.h>
#include "check.h"

int main(int argc, char **argv) {
  if (argc != 4) {
    fprintf(stderr, "usage: %s URDF OUT SECONDS\n", argv[0]);
    return 2;
  }
  ImpModel *model = NULL;
  CHECK(imp_model_from_urdf_file(argv[1], NULL, &model));
  ImpSim *sim = NULL;
  ImpWallTask task;
  CHECK(imp_sim_new_kinova_wall(&sim, &task));
  size_t nv = imp_model_nv(model);
  if (nv != task.nv || nv != imp_sim_nv(sim)) {
    fprintf(stderr, "joint counts differ: model %zu, task %zu\n", nv, task.nv);
    return 1;
  }

  /* The law by name; %.17g prints each double so that it reads back to the same bits. */
  char params[256];
  snprintf(params, sizeof params, "{\"k_t\": %.17g, \"k_o\": %.17g, \"joint_damping\": %.17g}",
           task.k_t, task.k_o, task.joint_damping);
  ImpCartesian *law = NULL;
  CHECK(imp_cartesian_new(model, params, &law));
  imp_model_free(model); /* the law keeps its own copy */

  ImpTrajectory *trajectory = NULL;
  CHECK(imp_trajectory_new(&task.home, &task.goal, task.t_start, task.t_end, &trajectory));

  FILE *out = fopen(argv[2], "wb");
  if (!out) {
    perror(argv[2]);
    return 1;
  }
  double q[IMP_MAX_NV], qd[IMP_MAX_NV], tau[IMP_MAX_NV];
  ImpState state = {q, qd, nv, {{0, 0, 0}, {0, 0, 0}}};
  ImpTorqueParts parts;
  long steps = (long)(atof(argv[3]) / task.dt + 0.5);
  double peak_force = 0.0;
  for (long k = 0; k < steps; ++k) {
    CHECK(imp_sim_read_state(sim, q, qd, nv, &state.wrench));
    ImpPoseReference reference;
    CHECK(imp_trajectory_sample(trajectory, imp_sim_time(sim), &reference, NULL));
    CHECK(imp_cartesian_update(law, &state, &reference, task.dt, tau, nv, &parts));
    if (parts.nv != nv || memcmp(parts.total, tau, nv * sizeof(double)) != 0) {
      fprintf(stderr, "the parts' total is not the torque\n");
      return 1;
    }
    if (fwrite(tau, sizeof(double), nv, out) != nv) {
      perror("fwrite");
      return 1;
    }
    CHECK(imp_sim_set_torques(sim, tau, nv));
    CHECK(imp_sim_step(sim));
    double force, depth;
    CHECK(imp_sim_contact(sim, &force, &depth));
    if (force > peak_force) peak_force = force;
  }
  if (fclose(out) != 0) {
    perror("fclose");
    return 1;
  }
  printf("steps %ld peak_contact_force_n %.6f\n", steps, peak_force);
  imp_trajectory_free(trajectory);
  imp_cartesian_free(law);
  imp_sim_free(sim);
  return 0;
}
