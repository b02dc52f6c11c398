/* Bad inputs through the C ABI: every call returns its status code with a message, and
 * nothing aborts. Usage: bad_inputs URDF */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "check.h"

static int failures = 0;

/* `call` must return `expected` and leave a message containing `needle`. */
#define EXPECT(call, expected, needle)                                                   \
  do {                                                                                   \
    ImpStatus got_ = (call);                                                             \
    const char *msg_ = imp_last_error_message();                                         \
    if (got_ != (expected) || strstr(msg_, (needle)) == NULL) {                          \
      fprintf(stderr, "%s:%d: %s returned %s (\"%s\"), expected %s with \"%s\"\n",       \
              __FILE__, __LINE__, #call, imp_status_name(got_), msg_,                   \
              imp_status_name(expected), (needle));                                     \
      ++failures;                                                                        \
    }                                                                                    \
  } while (0)

int main(int argc, char **argv) {
  if (argc != 2) return 2;
  ImpModel *model = NULL;
  /* Models. */
  EXPECT(imp_model_from_urdf_file(NULL, NULL, &model), IMP_STATUS_NULL_POINTER, "path");
  EXPECT(imp_model_from_urdf_file(argv[1], NULL, NULL), IMP_STATUS_NULL_POINTER, "out");
  EXPECT(imp_model_from_urdf_file("/no/such/robot.urdf", NULL, &model), IMP_STATUS_MODEL,
         "robot.urdf");
  EXPECT(imp_model_from_urdf_file("/", NULL, &model), IMP_STATUS_MODEL, "regular file");
  const char broken[] = "<robot name=\"r\"><link name=\"a\"/><joint";
  EXPECT(imp_model_from_urdf_string(broken, sizeof broken - 1, NULL, &model), IMP_STATUS_MODEL,
         "");
  /* A length beyond the limit is refused before a byte is read. */
  EXPECT(imp_model_from_urdf_string(broken, (size_t)17 << 20, NULL, &model), IMP_STATUS_MODEL,
         "bytes");
  const char not_utf8[] = "<robot \xff\xfe>";
  EXPECT(imp_model_from_urdf_string(not_utf8, sizeof not_utf8 - 1, NULL, &model),
         IMP_STATUS_MODEL, "UTF-8");
  EXPECT(imp_model_from_urdf_file(argv[1], "no_such_link", &model), IMP_STATUS_INVALID_ARGUMENT,
         "no_such_link");
  if (model != NULL) {
    fprintf(stderr, "a failed call wrote a handle\n");
    ++failures;
  }
  CHECK(imp_model_from_urdf_file(argv[1], NULL, &model));
  size_t nv = imp_model_nv(model);
  if (imp_model_nv(NULL) != 0) ++failures;
  size_t frame = 0;
  EXPECT(imp_model_frame(model, "nowhere", &frame), IMP_STATUS_INVALID_ARGUMENT, "nowhere");

  /* Building laws: parameters by name, as JSON. */
  const char *good = "{\"k_t\": 300, \"k_o\": 20, \"joint_damping\": 0.5,"
                     " \"limits\": {\"effort\": 30, \"non_finite\": \"error\"}}";
  ImpCartesian *law = NULL;
  EXPECT(imp_cartesian_new(model, NULL, &law), IMP_STATUS_NULL_POINTER, "params_json");
  EXPECT(imp_cartesian_new(NULL, good, &law), IMP_STATUS_NULL_POINTER, "model");
  EXPECT(imp_cartesian_new(model, "{\"k_t\": 300, \"k_o\": 20, \"joint_damping\": -1}", &law),
         IMP_STATUS_INVALID_ARGUMENT, "joint_damping");
  EXPECT(imp_cartesian_new(model, "{\"k_t\": 300, \"k_o\": 20, \"joint_damping\": [1, 1]}", &law),
         IMP_STATUS_DIMENSION_MISMATCH, "joint_damping");
  EXPECT(imp_cartesian_new(model, "{\"k_t\": [[300, 50, 0], [0, 300, 0], [0, 0, 300]], \"k_o\": 20}",
                           &law),
         IMP_STATUS_INVALID_ARGUMENT, "K_t"); /* not symmetric */
  EXPECT(imp_cartesian_new(model, "{\"k_t\": 300, \"k_o\": 20, \"stiffness_frame\": \"sideways\"}",
                           &law),
         IMP_STATUS_INVALID_ARGUMENT, "stiffness_frame");
  EXPECT(imp_cartesian_new(model, "{\"k_t\": 300, \"k_o\": 20, \"frame\": 100000}", &law),
         IMP_STATUS_INVALID_ARGUMENT, "frame");
  EXPECT(imp_cartesian_new(model, "{\"k_t\": 300, \"k_o\": 20, \"limits\": {\"non_finite\": 5}}",
                           &law),
         IMP_STATUS_INVALID_ARGUMENT, "non_finite");
  EXPECT(imp_cartesian_new(model, "{\"k_t\": 300, \"k_o\": 20, \"limits\": {\"effort\": nan}}",
                           &law),
         IMP_STATUS_INVALID_ARGUMENT, "");
  EXPECT(imp_cartesian_new(model, "{\"k_t\": 300, \"k_o\": 20, \"k_x\": 1}", &law),
         IMP_STATUS_INVALID_ARGUMENT, "k_x");
  EXPECT(imp_cartesian_new(model, "{\"k_t\": 300}", &law), IMP_STATUS_INVALID_ARGUMENT, "k_o");
  if (law != NULL) {
    fprintf(stderr, "a failed call wrote a handle\n");
    ++failures;
  }
  CHECK(imp_cartesian_new(model, good, &law));
  /* Its parameters come back as JSON; a short buffer is refused, the length still given. */
  size_t len = 0;
  CHECK(imp_cartesian_params(law, NULL, 0, &len));
  char small[8];
  EXPECT(imp_cartesian_params(law, small, sizeof small, &len), IMP_STATUS_INVALID_ARGUMENT, "buf");
  char *text = (char *)malloc(len + 1);
  CHECK(imp_cartesian_params(law, text, len + 1, &len));
  if (strlen(text) != len || strstr(text, "\"non_finite\":\"error\"") == NULL) {
    fprintf(stderr, "params: %s\n", text);
    ++failures;
  }
  ImpCartesian *again = NULL;
  CHECK(imp_cartesian_new(model, text, &again));
  imp_cartesian_free(again);
  free(text);
  /* Run-time changes by name: bad ones are refused naming the key, and change nothing. */
  EXPECT(imp_cartesian_set_params(NULL, "{}"), IMP_STATUS_NULL_POINTER, "law");
  EXPECT(imp_cartesian_set_params(law, NULL), IMP_STATUS_NULL_POINTER, "changes_json");
  EXPECT(imp_cartesian_set_params(law, "{\"frame\": 0}"), IMP_STATUS_INVALID_ARGUMENT, "frame");
  EXPECT(imp_cartesian_set_params(law, "{\"k_q\": 1}"), IMP_STATUS_INVALID_ARGUMENT, "k_q");
  EXPECT(imp_cartesian_set_params(law, "{\"k_t\": \"stiff\"}"), IMP_STATUS_INVALID_ARGUMENT,
         "k_t");
  EXPECT(imp_cartesian_set_params(law, "[1]"), IMP_STATUS_INVALID_ARGUMENT, "JSON object");
  EXPECT(imp_cartesian_set_params(law, "{\"k_t\": 500, \"gravity_compensation\": false}"),
         IMP_STATUS_INVALID_ARGUMENT, "gravity_compensation");
  CHECK(imp_cartesian_set_params(law, "{\"k_t\": 500}"));
  char changed[4096];
  CHECK(imp_cartesian_params(law, changed, sizeof changed, &len));
  if (strstr(changed, "\"k_t\":[[500.0,0.0,0.0]") == NULL ||
      strstr(changed, "\"gravity_compensation\":true") == NULL) {
    fprintf(stderr, "set_params: %s\n", changed);
    ++failures;
  }

  /* Updates. */
  double q[IMP_MAX_NV] = {0}, qd[IMP_MAX_NV] = {0}, tau[IMP_MAX_NV];
  ImpState state = {q, qd, nv, {{0, 0, 0}, {0, 0, 0}}};
  ImpPoseReference reference;
  CHECK(imp_model_frame_pose(model, q, nv, IMP_EE_FRAME, &reference.pose));
  memset(&reference.twist, 0, sizeof reference.twist);
  memset(&reference.acceleration, 0, sizeof reference.acceleration);
  EXPECT(imp_cartesian_update(law, &state, NULL, 1e-3, tau, nv, NULL), IMP_STATUS_INVALID_ARGUMENT,
         "no reference");
  EXPECT(imp_cartesian_update(NULL, &state, &reference, 1e-3, tau, nv, NULL),
         IMP_STATUS_NULL_POINTER, "law");
  EXPECT(imp_cartesian_update(law, NULL, &reference, 1e-3, tau, nv, NULL),
         IMP_STATUS_NULL_POINTER, "state");
  EXPECT(imp_cartesian_update(law, &state, &reference, 1e-3, NULL, nv, NULL),
         IMP_STATUS_NULL_POINTER, "tau");
  EXPECT(imp_cartesian_update(law, &state, &reference, 1e-3, tau, nv + 1, NULL),
         IMP_STATUS_DIMENSION_MISMATCH, "tau");
  state.nv = nv - 1;
  EXPECT(imp_cartesian_update(law, &state, &reference, 1e-3, tau, nv, NULL),
         IMP_STATUS_DIMENSION_MISMATCH, "");
  state.nv = 1000;
  EXPECT(imp_cartesian_update(law, &state, &reference, 1e-3, tau, nv, NULL),
         IMP_STATUS_DIMENSION_MISMATCH, "IMP_MAX_NV");
  state.nv = nv;
  state.q = NULL;
  EXPECT(imp_cartesian_update(law, &state, &reference, 1e-3, tau, nv, NULL),
         IMP_STATUS_NULL_POINTER, "state.q");
  state.q = q;
  EXPECT(imp_cartesian_update(law, &state, &reference, 0.0, tau, nv, NULL),
         IMP_STATUS_INVALID_ARGUMENT, "dt");
  EXPECT(imp_cartesian_update(law, &state, &reference, NAN, tau, nv, NULL),
         IMP_STATUS_INVALID_ARGUMENT, "dt");
  ImpPoseReference zero = reference;
  memset(zero.pose.quaternion, 0, sizeof zero.pose.quaternion);
  EXPECT(imp_cartesian_update(law, &state, &zero, 1e-3, tau, nv, NULL),
         IMP_STATUS_INVALID_ARGUMENT, "quaternion");
  q[3] = NAN; /* under IMP_NAN_POLICY_ERROR */
  EXPECT(imp_cartesian_update(law, &state, &reference, 1e-3, tau, nv, NULL),
         IMP_STATUS_NON_FINITE, "");
  q[3] = 0.0;
  EXPECT(imp_cartesian_set_posture(law, q, nv), IMP_STATUS_INVALID_ARGUMENT, "posture");
  ImpStiffnessFrame tip = {IMP_STIFFNESS_FRAME_TIP, {0, 0, 0, 1}};
  EXPECT(imp_cartesian_set_stiffness_frame(law, &tip, -1.0), IMP_STATUS_INVALID_ARGUMENT,
         "duration");
  tip.kind = 7;
  EXPECT(imp_cartesian_set_stiffness_frame(law, &tip, 0.0), IMP_STATUS_INVALID_ARGUMENT, "kind 7");
  ImpPayload payload = {IMP_EE_FRAME, -2.0, {0, 0, 0.05}, {0}, false};
  EXPECT(imp_cartesian_set_payload(law, &payload), IMP_STATUS_MODEL, "mass");
  payload.mass = 1e9;
  EXPECT(imp_cartesian_set_payload(law, &payload), IMP_STATUS_MODEL, "mass");
  CHECK(imp_cartesian_update(law, &state, &reference, 1e-3, tau, nv, NULL));
  for (size_t i = 0; i < nv; ++i) {
    if (!isfinite(tau[i])) {
      fprintf(stderr, "non-finite torque\n");
      ++failures;
    }
  }
  imp_cartesian_free(law);

  /* The default policy answers NaN with a flagged safe torque. */
  CHECK(imp_cartesian_new(model, "{\"k_t\": 300, \"k_o\": 20, \"joint_damping\": 0.5}", &law));
  ImpTorqueParts parts;
  qd[1] = NAN;
  CHECK(imp_cartesian_update(law, &state, &reference, 1e-3, tau, nv, &parts));
  if (!parts.flags.safe_torque || !parts.flags.non_finite_input) {
    fprintf(stderr, "a NaN state was not flagged\n");
    ++failures;
  }
  for (size_t i = 0; i < nv; ++i) {
    if (!isfinite(tau[i])) ++failures;
  }
  qd[1] = 0.0;
  imp_cartesian_free(law);

  /* Other laws, the simulator, trajectories. */
  ImpJointPid *pid = NULL;
  CHECK(imp_joint_pid_new(model, "{\"kp\": 10, \"ki\": 0, \"kd\": 1}", &pid));
  double damping[IMP_MAX_NV] = {0};
  ImpJointPidGains gains = {damping, damping, NULL, nv, INFINITY, false, true};
  EXPECT(imp_joint_pid_set_gains(pid, &gains), IMP_STATUS_NULL_POINTER, "gains.kd");
  EXPECT(imp_joint_pid_stop(pid), IMP_STATUS_INVALID_ARGUMENT, "supervision");
  CHECK(imp_joint_pid_feed_reference(pid)); /* nothing to feed: not an error */
  imp_joint_pid_free(pid);
  EXPECT(imp_joint_pid_new(model,
                           "{\"kp\": 10, \"ki\": 0, \"kd\": 1,"
                           " \"supervision\": {\"watchdog\": {\"timeout\": -1}}}",
                           &pid),
         IMP_STATUS_INVALID_ARGUMENT, "watchdog.timeout");
  /* A watchdog of 2 ms that stops: stale from the third period after the last feed. */
  CHECK(imp_joint_pid_new(model,
                          "{\"kp\": 10, \"ki\": 0, \"kd\": 1, \"supervision\":"
                          " {\"watchdog\": {\"timeout\": 0.002, \"then\": \"stop\"}}}",
                          &pid));
  ImpJointReference hold = {q, NULL, nv};
  CHECK(imp_joint_pid_set_reference(pid, &hold));
  for (int k = 0; k < 4; ++k) {
    CHECK(imp_joint_pid_update(pid, &state, NULL, 1e-3, tau, nv, &parts));
    bool late = k >= 3;
    if (parts.flags.reference_stale != late || parts.flags.stopping != late) {
      fprintf(stderr, "watchdog: period %d stale %d stopping %d\n", k,
              parts.flags.reference_stale, parts.flags.stopping);
      ++failures;
    }
  }
  CHECK(imp_joint_pid_reset(pid));
  CHECK(imp_joint_pid_stop(pid));
  CHECK(imp_joint_pid_feed_reference(pid));
  CHECK(imp_joint_pid_update(pid, &state, NULL, 1e-3, tau, nv, &parts));
  if (!parts.flags.stopping || parts.flags.reference_stale) {
    fprintf(stderr, "stop: not stopping after imp_joint_pid_stop\n");
    ++failures;
  }
  imp_joint_pid_free(pid);
  ImpHogan *s1 = NULL;
  EXPECT(imp_hogan_new(model, "{\"mass\": [0, 1, 1, 1, 1, 1], \"stiffness\": 100}", &s1),
         IMP_STATUS_INVALID_ARGUMENT, "M_d");
  ImpTrajectory *trajectory = NULL;
  EXPECT(imp_trajectory_new(&reference.pose, &reference.pose, 2.0, 1.0, &trajectory),
         IMP_STATUS_INVALID_ARGUMENT, "");
  ImpSim *sim = NULL;
  CHECK(imp_sim_new_kinova_wall(&sim, NULL));
  EXPECT(imp_sim_read_state(sim, q, qd, nv + 2, NULL), IMP_STATUS_DIMENSION_MISMATCH, "q");
  tau[0] = NAN;
  EXPECT(imp_sim_set_torques(sim, tau, nv), IMP_STATUS_SIMULATOR, "non-finite");
  if (imp_sim_backend(sim) != IMP_BACKEND_CORE) {
    fprintf(stderr, "kinova-wall's scene runs on the core backend, got %d\n", imp_sim_backend(sim));
    ++failures;
  }
  EXPECT(imp_sim_set_backend(sim, 7), IMP_STATUS_INVALID_ARGUMENT, "IMP_BACKEND_CORE");
  CHECK(imp_sim_set_backend(sim, IMP_BACKEND_RAPIER));
  if (imp_sim_backend(sim) != IMP_BACKEND_RAPIER || imp_sim_backend(NULL) != -1) {
    fprintf(stderr, "imp_sim_backend after the switch: %d\n", imp_sim_backend(sim));
    ++failures;
  }
  EXPECT(imp_sim_new_robot("/no/such.urdf", q, nv, 0.0, &sim), IMP_STATUS_MODEL, "such.urdf");
  imp_sim_free(sim);
  imp_model_free(model);

  /* Freeing null is a no-op; unknown codes have a name. */
  imp_model_free(NULL);
  imp_cartesian_free(NULL);
  imp_hogan_free(NULL);
  imp_joint_pid_free(NULL);
  imp_adaptive_force_free(NULL);
  imp_trajectory_free(NULL);
  imp_sim_free(NULL);
  if (strcmp(imp_status_name(999), "IMP_STATUS_UNKNOWN") != 0) ++failures;
  if (failures) {
    fprintf(stderr, "%d failures\n", failures);
    return 1;
  }
  printf("all bad inputs refused\n");
  return 0;
}
