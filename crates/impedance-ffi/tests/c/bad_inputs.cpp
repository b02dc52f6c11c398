// The C++ wrapper turns bad inputs into impedance::Error with the status and message, and
// try_update reports them without throwing. Usage: bad_inputs URDF
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "impedance.hpp"

static int failures = 0;

template <class F>
void expect_error(ImpStatus expected, const char *needle, F &&f) {
  try {
    f();
    std::fprintf(stderr, "no error, expected %s\n", imp_status_name(expected));
    ++failures;
  } catch (const impedance::Error &e) {
    if (e.status() != expected || std::string(e.what()).find(needle) == std::string::npos) {
      std::fprintf(stderr, "got \"%s\", expected %s with \"%s\"\n", e.what(),
                   imp_status_name(expected), needle);
      ++failures;
    }
  }
}

int main(int argc, char **argv) {
  if (argc != 2) return 2;
  expect_error(IMP_STATUS_MODEL, "missing.urdf",
               [] { impedance::Model::from_urdf_file("/missing.urdf"); });
  expect_error(IMP_STATUS_MODEL, "", [] { impedance::Model::from_urdf_string("<robot"); });
  auto model = impedance::Model::from_urdf_file(argv[1]);
  const std::size_t nv = model.nv();
  expect_error(IMP_STATUS_INVALID_ARGUMENT, "k_o",
               [&] { impedance::Cartesian missing(model, R"({"k_t": 300})"); });
  impedance::Cartesian law(model, R"({"k_t": 300, "k_o": 20})");
  // Its parameters round-trip through the constructor.
  impedance::Cartesian twin(model, law.params());
  if (twin.params() != law.params()) throw std::runtime_error("params do not round-trip");
  // A run-time change by name shows in params; a construction-only one throws, naming it.
  twin.set_params(R"({"k_o": 40})");
  if (twin.params() == law.params()) throw std::runtime_error("set_params changed nothing");
  expect_error(IMP_STATUS_INVALID_ARGUMENT, "frame", [&] { twin.set_params(R"({"frame": 0})"); });
  std::vector<double> q(nv, 0.0), qd(nv, 0.0), tau(nv), short_tau(nv - 1);
  impedance::State state{q, qd, {}};
  ImpPoseReference reference{model.frame_pose(q), {}, {}};
  expect_error(IMP_STATUS_DIMENSION_MISMATCH, "tau",
               [&] { law.update(state, reference, 1e-3, short_tau); });
  expect_error(IMP_STATUS_INVALID_ARGUMENT, "dt", [&] { law.update(state, reference, -1.0, tau); });
  // A qd shorter than q: refused before the C call could read past its end.
  std::vector<double> short_qd(nv - 1, 0.0);
  impedance::State torn{q, short_qd, {}};
  expect_error(IMP_STATUS_DIMENSION_MISMATCH, "qd",
               [&] { law.update(torn, reference, 1e-3, tau); });
  if (law.try_update(torn, &reference, 1e-3, tau) != IMP_STATUS_DIMENSION_MISMATCH) ++failures;
  expect_error(IMP_STATUS_INVALID_ARGUMENT, "posture", [&] { law.set_posture(q); });
  if (law.try_update(state, nullptr, 1e-3, tau) != IMP_STATUS_INVALID_ARGUMENT) ++failures;
  law.set_reference(reference);
  if (law.try_update(state, nullptr, 1e-3, tau) != IMP_STATUS_OK) ++failures;
  for (double t : tau) {
    if (!std::isfinite(t)) ++failures;
  }
  auto sim = impedance::Sim::kinova_wall();
  expect_error(IMP_STATUS_DIMENSION_MISMATCH, "", [&] { sim.set_torques(short_tau); });
  if (failures) {
    std::fprintf(stderr, "%d failures\n", failures);
    return 1;
  }
  std::printf("all C++ errors raised\n");
  return 0;
}
