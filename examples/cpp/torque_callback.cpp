// A control loop with libfranka's torque-callback shape, driving paper S0's Cartesian
// impedance through the C ABI, with our simulator standing in for the robot (kinova-wall:
// the tip pushes 5 cm into a soft skin). Paced at 1 kHz by a real-time clock, or as fast as
// possible with --fast. Prints the latency of the control call through the ABI (p50, p99,
// p99.9, max) and the missed deadlines.
//
// Build and run from the repository's root (docs/deploy.md has the CMake way):
//   cargo build --release -p impedance-ffi
//   c++ -std=c++17 -O2 -I include examples/cpp/torque_callback.cpp
//       target/release/libimpedance_ffi.a -lpthread -ldl -lm -o torque_callback
//   ./torque_callback [--fast] [--seconds S] [--urdf urdf/kinova_gen3.urdf] [--realtime]
//
// Its libfranka form (-DIMPEDANCE_LIBFRANKA, compiled against libfranka's headers and linked
// with libfranka) runs the same law on a Franka instead, holding the pose it starts in:
//   c++ -std=c++17 -O2 -DIMPEDANCE_LIBFRANKA -I include -I <libfranka>/include
//       examples/cpp/torque_callback.cpp target/release/libimpedance_ffi.a -lfranka
//       -lpthread -ldl -lm -o torque_callback_franka
//   ./torque_callback_franka --host 172.16.0.2 [--callbacks N] [--urdf urdf/franka_panda.urdf] [--realtime]
// (--realtime: libfranka's kEnforce; without it kIgnore, e.g. against a simulated server.)
#include <sched.h>
#include <sys/mman.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#ifdef IMPEDANCE_LIBFRANKA
#include <franka/exception.h>
#include <franka/robot.h>
#include <time.h>

#include <array>
#else
#include "franka_like.hpp"
#endif
#include "impedance.hpp"

namespace {

struct Options {
  bool fast = false;
  bool realtime = false;
  double seconds = 6.0;
#ifdef IMPEDANCE_LIBFRANKA
  std::string urdf = "urdf/franka_panda.urdf";
  std::string host;
  long callbacks = 10000;
#else
  std::string urdf = "urdf/kinova_gen3.urdf";
#endif
};

Options parse(int argc, char **argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--fast") {
      o.fast = true;
    } else if (a == "--realtime") {
      o.realtime = true;
    } else if (a == "--seconds" && i + 1 < argc) {
      o.seconds = std::atof(argv[++i]);
    } else if (a == "--urdf" && i + 1 < argc) {
      o.urdf = argv[++i];
#ifdef IMPEDANCE_LIBFRANKA
    } else if (a == "--host" && i + 1 < argc) {
      o.host = argv[++i];
    } else if (a == "--callbacks" && i + 1 < argc) {
      o.callbacks = std::atol(argv[++i]);
#endif
    } else {
      std::fprintf(stderr, "usage: %s [--fast] [--seconds S] [--urdf PATH] [--realtime]\n",
                   argv[0]);
      std::exit(2);
    }
  }
  if (!(o.seconds > 0.0)) {
    std::fprintf(stderr, "--seconds must be positive\n");
    std::exit(2);
  }
#ifdef IMPEDANCE_LIBFRANKA
  if (o.host.empty() || o.callbacks <= 0) {
    std::fprintf(stderr, "the libfranka form needs --host HOST (and a positive --callbacks)\n");
    std::exit(2);
  }
#endif
  return o;
}

/// SCHED_FIFO and locked memory, as a real robot loop runs (needs the privilege).
void request_realtime() {
  sched_param p{};
  p.sched_priority = 80;
  const bool fifo = sched_setscheduler(0, SCHED_FIFO, &p) == 0;
  const bool locked = mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
  std::printf("realtime: SCHED_FIFO %s, memory %s\n", fifo ? "on" : "refused",
              locked ? "locked" : "not locked");
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(p * (v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

void latency_row(const char *name, const std::vector<double> &v) {
  std::printf("%-34s %8.2f %8.2f %8.2f %8.2f\n", name, percentile(v, 0.5), percentile(v, 0.99),
              percentile(v, 0.999), *std::max_element(v.begin(), v.end()));
}

#ifdef IMPEDANCE_LIBFRANKA
double now_seconds() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// The law on a Franka through libfranka: hold the start pose for `--callbacks` periods. The
/// robot compensates gravity, so ours is off.
int run_on_franka(const Options &o) {
  franka::Robot robot(o.host, o.realtime ? franka::RealtimeConfig::kEnforce
                                         : franka::RealtimeConfig::kIgnore);
  auto model = impedance::Model::from_urdf_file(o.urdf);
  // libfranka's torques are on top of gravity: ours is off.
  impedance::Cartesian law(model, R"({"k_t": 600, "k_o": 40, "joint_damping": [4, 4, 4, 4, 1, 1, 1],
                                      "gravity_compensation": false})");
  const franka::RobotState start = robot.readOnce();
  const ImpPoseReference hold{model.frame_pose(start.q), {}, {}};
  std::vector<double> call_us;
  call_us.reserve(static_cast<std::size_t>(o.callbacks));
  long calls = 0;
  ImpStatus failure = IMP_STATUS_OK;
  robot.control([&](const franka::RobotState &s, franka::Duration period) -> franka::Torques {
    std::array<double, 7> tau{};
    impedance::State state{s.q, s.dq, {}};
    for (int i = 0; i < 3; ++i) {
      state.wrench.force[i] = s.O_F_ext_hat_K[i];
      state.wrench.torque[i] = s.O_F_ext_hat_K[i + 3];
    }
    const double dt = period.toSec() > 0.0 ? period.toSec() : 1e-3;  // 0 on the first call
    const double t0 = now_seconds();
    const ImpStatus status = law.try_update(state, &hold, dt, tau);
    call_us.push_back(1e6 * (now_seconds() - t0));
    ++calls;
    if (status != IMP_STATUS_OK) {
      failure = status;
      return franka::MotionFinished(franka::Torques(tau));
    }
    if (calls >= o.callbacks) return franka::MotionFinished(franka::Torques(tau));
    return tau;
  });
  if (failure != IMP_STATUS_OK) {
    std::fprintf(stderr, "control stopped: %s: %s\n", imp_status_name(failure),
                 imp_last_error_message());
    return 1;
  }
  const franka::RobotState end = robot.readOnce();
  double drift = 0.0;
  for (std::size_t i = 0; i < 7; ++i) drift = std::max(drift, std::fabs(end.q[i] - start.q[i]));
  std::printf("libfranka %s: held the pose for %ld callbacks, largest joint drift %.6f rad\n",
              o.host.c_str(), calls, drift);
  std::printf("%-34s %8s %8s %8s %8s\n", "latency [us]", "p50", "p99", "p99.9", "max");
  latency_row("imp_cartesian_update (ABI call)", call_us);
  return 0;
}
#endif

}  // namespace

int main(int argc, char **argv) try {
  const Options options = parse(argc, argv);
  if (options.realtime) request_realtime();
#ifdef IMPEDANCE_LIBFRANKA
  return run_on_franka(options);
#else

  auto model = impedance::Model::from_urdf_file(options.urdf);
  ImpWallTask task;
  franka_like::Robot robot(impedance::Sim::kinova_wall(&task));
  const std::size_t nv = model.nv();
  if (nv != franka_like::kJoints) throw std::runtime_error("the example drives a 7-joint arm");

  // The law by name; %.17g prints each double so that it reads back to the same bits.
  char params[256];
  std::snprintf(params, sizeof params, R"({"k_t": %.17g, "k_o": %.17g, "joint_damping": %.17g})",
                task.k_t, task.k_o, task.joint_damping);
  impedance::Cartesian law(model, params);
  impedance::Trajectory trajectory(task.home, task.goal, task.t_start, task.t_end);

  // Everything the callback touches is made before the loop: it allocates nothing.
  std::vector<double> call_us;
  call_us.reserve(static_cast<std::size_t>(options.seconds / task.dt) + 1);
  ImpStatus failure = IMP_STATUS_OK;
  auto callback = [&](const franka_like::RobotState &s, franka_like::Duration period) {
    franka_like::Torques out;
    impedance::State state{s.q, s.dq, {}};
    for (int i = 0; i < 3; ++i) {
      state.wrench.force[i] = s.O_F_ext_hat_K[i];
      state.wrench.torque[i] = s.O_F_ext_hat_K[i + 3];
    }
    const ImpPoseReference reference = trajectory.sample(s.time);
    const double t0 = franka_like::now_seconds();
    const ImpStatus status = law.try_update(state, &reference, period.toSec(), out.tau_J);
    call_us.push_back(1e6 * (franka_like::now_seconds() - t0));
    if (status != IMP_STATUS_OK) {
      failure = status;
      out.tau_J.fill(0.0);
      out.motion_finished = true;  // libfranka would stop the robot
    }
    return out;
  };
  const auto report = robot.control(callback, !options.fast, options.seconds);
  if (failure != IMP_STATUS_OK) {
    std::fprintf(stderr, "control stopped: %s: %s\n", imp_status_name(failure),
                 imp_last_error_message());
    return 1;
  }
  const auto contact = robot.sim().contact();
  std::printf("%s loop, %ld ticks of %.1f ms (%.2f s simulated), contact force at the end %.3f N\n",
              options.fast ? "unpaced" : "paced 1 kHz", report.ticks, 1e3 * task.dt,
              robot.sim().time(), contact.first);
  std::printf("%-34s %8s %8s %8s %8s\n", "latency [us]", "p50", "p99", "p99.9", "max");
  latency_row("imp_cartesian_update (ABI call)", call_us);
  latency_row("whole callback (+ reference)", report.callback_us);
  std::printf("missed deadlines: %ld of %ld ticks%s\n", report.missed_deadlines, report.ticks,
              options.fast ? " (unpaced: not applicable)" : "");
  return 0;
#endif
} catch (const std::exception &e) {
  std::fprintf(stderr, "%s\n", e.what());
  return 1;
}
