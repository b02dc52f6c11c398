// Pinocchio's side of benches/compare: the same algorithms on the same URDF and inputs as
// benches/examples/compare_ours.rs, timed the same way. Prints "name microseconds" lines.
//
// Usage: pinocchio_bench <urdf> <frame> <calls> <repeats>
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/parsers/urdf.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

namespace pin = pinocchio;

// The median over `repeats` of the mean time per call of `calls` calls [µs].
static double time_us(int calls, int repeats, const std::function<void(int)>& f) {
  std::vector<double> per_call;
  for (int r = 0; r < repeats; ++r) {
    auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < calls; ++k) f(k);
    auto t1 = std::chrono::steady_clock::now();
    per_call.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count() / calls);
  }
  std::sort(per_call.begin(), per_call.end());
  return per_call[per_call.size() / 2];
}

int main(int argc, char** argv) {
  if (argc < 5) {
    std::fprintf(stderr, "usage: %s <urdf> <frame> <calls> <repeats>\n", argv[0]);
    return 2;
  }
  pin::Model model;
  pin::urdf::buildModel(argv[1], model);
  pin::Data data(model);
  const auto frame = model.getFrameId(argv[2]);
  const int calls = std::atoi(argv[3]), repeats = std::atoi(argv[4]);
  // The two configurations the benches alternate between (so no cache ever hits), the same
  // velocity and acceleration/torque as compare_ours.rs.
  Eigen::VectorXd q[2] = {Eigen::VectorXd(model.nq), Eigen::VectorXd(model.nq)};
  q[0] << 0.0, 0.2617993877991494, 3.141592653589793, -2.2689280275926285, 0.0, 0.9599310885968813,
      1.5707963267948966;
  q[1] << 0.3, 0.5, 2.9, -2.0, 0.4, 0.7, 1.2;
  Eigen::VectorXd v(model.nv), a(model.nv);
  v << 0.3, -0.2, 0.5, 0.1, -0.4, 0.6, -0.1;
  a << 0.1, 0.2, -0.3, 0.4, -0.5, 0.6, -0.7;
  pin::Data::Matrix6x J(6, model.nv);
  double sink = 0.0;
  auto report = [&](const char* name, double us) { std::printf("%s %.4f\n", name, us); };
  report("fk_jacobian", time_us(calls, repeats, [&](int k) {
           // Pinocchio's idiom for ours (every body's and frame's pose, then one frame's
           // Jacobian in world-aligned axes): joint Jacobians with FK, frame placements, the
           // frame's Jacobian.
           J.setZero();
           pin::computeJointJacobians(model, data, q[k & 1]);
           pin::updateFramePlacements(model, data);
           pin::getFrameJacobian(model, data, frame, pin::LOCAL_WORLD_ALIGNED, J);
           sink += J(0, 0);
         }));
  report("gravity", time_us(calls, repeats, [&](int k) {
           sink += pin::computeGeneralizedGravity(model, data, q[k & 1])[0];
         }));
  report("rnea", time_us(calls, repeats, [&](int k) {
           sink += pin::rnea(model, data, q[k & 1], v, a)[0];
         }));
  report("crba", time_us(calls, repeats, [&](int k) {
           // The default convention (LOCAL): Pinocchio's fastest CRBA.
           sink += pin::crba(model, data, q[k & 1])(0, 0);
         }));
  report("forward_dynamics", time_us(calls, repeats, [&](int k) {
           sink += pin::aba(model, data, q[k & 1], v, a)[0];
         }));
  std::fprintf(stderr, "(checksum %g)\n", sink);
  return 0;
}
