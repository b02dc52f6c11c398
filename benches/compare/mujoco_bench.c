/* MuJoCo's mj_step on the models of mujoco_model.py, timed like our sim_period example: the
 * best of REPEATS runs of CALLS steps, each from the home pose at rest, with the same joint
 * hold as ours (`qfrc_applied = g(q_home) + KP (q_home − q) − KD q̇`, g its qfrc_bias at the
 * start), so the tip stays in the skin. Prints `mujoco_<name>_step µs-per-step` and, on stderr,
 * the share of steps with a contact and the last normal force (the skin is touched).
 *
 *   mujoco_bench MODEL.xml NAME CALLS REPEATS
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include <mujoco/mujoco.h>

static const double HOME_DEG[7] = {0.0, 15.0, 180.0, -130.0, 0.0, 55.0, 90.0};

static double now_s(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* The joint hold's gains [N·m/rad, N·m·s/rad] (as sim_period's). */
#define KP 100.0
#define KD 5.0

static double q_home[7], g_home[7];

static void start(const mjModel* m, mjData* d) {
  mj_resetData(m, d);
  for (int i = 0; i < 7; i++) d->qpos[i] = q_home[i] = HOME_DEG[i] * 3.14159265358979323846 / 180.0;
  mj_forward(m, d);
  for (int i = 0; i < 7; i++) g_home[i] = d->qfrc_bias[i];
}

static void hold(mjData* d) {
  for (int i = 0; i < 7; i++)
    d->qfrc_applied[i] = g_home[i] + KP * (q_home[i] - d->qpos[i]) - KD * d->qvel[i];
}

int main(int argc, char** argv) {
  if (argc < 5) {
    fprintf(stderr, "usage: %s MODEL.xml NAME CALLS REPEATS\n", argv[0]);
    return 2;
  }
  char err[1000] = "";
  mjModel* m = mj_loadXML(argv[1], NULL, err, sizeof err);
  if (!m) {
    fprintf(stderr, "%s: %s\n", argv[1], err);
    return 1;
  }
  if (m->nv != 7) {
    fprintf(stderr, "%s: expected 7 DoF, got %ld\n", argv[1], (long)m->nv);
    return 1;
  }
  mjData* d = mj_makeData(m);
  long calls = atol(argv[3]);
  int repeats = atoi(argv[4]);
  double best = INFINITY;
  long touching = 0;
  for (int r = 0; r < repeats; r++) {
    start(m, d);
    touching = 0;
    double t0 = now_s();
    for (long k = 0; k < calls; k++) {
      hold(d);
      mj_step(m, d);
      touching += d->ncon > 0;
    }
    double us = (now_s() - t0) * 1e6 / (double)calls;
    if (us < best) best = us;
  }
  double f[6] = {0}, fn = 0.0;
  for (int i = 0; i < d->ncon; i++) {
    mj_contactForce(m, d, i, f);
    fn += fabs(f[0]);
  }
  fprintf(stderr, "%s: a contact in %.1f %% of the steps, last normal force %.3f N\n", argv[2],
          100.0 * (double)touching / (double)calls, fn);
  printf("mujoco_%s_step %.3f\n", argv[2], best);
  mj_deleteData(d);
  mj_deleteModel(m);
  return 0;
}
