// impedance: a header-only C++17 RAII wrapper of the C ABI (include/impedance.h).
//
// Handles are move-only objects freed by their destructors; failures throw
// impedance::Error (with the status code and the library's message), and every update also
// has a noexcept form, try_update, returning the status for loops that must not throw.
// Arrays go in and out as impedance::Span (std::span where the standard library has it).
#ifndef IMPEDANCE_HPP
#define IMPEDANCE_HPP

#include <array>
#include <cstddef>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "impedance.h"

#if defined(__has_include)
#if __has_include(<span>) && __cplusplus > 201703L
#include <span>
#endif
#endif

namespace impedance {

#if defined(__cpp_lib_span)
template <class T>
using Span = std::span<T>;
#else
/// A view of `size` contiguous `T` (std::span's subset used here, for C++17).
template <class T>
class Span {
 public:
  constexpr Span() noexcept = default;
  constexpr Span(T *data, std::size_t size) noexcept : data_(data), size_(size) {}
  template <std::size_t N>
  constexpr Span(T (&a)[N]) noexcept : data_(a), size_(N) {}
  template <class U, std::size_t N>
  constexpr Span(std::array<U, N> &a) noexcept : data_(a.data()), size_(N) {}
  template <class U, std::size_t N>
  constexpr Span(const std::array<U, N> &a) noexcept : data_(a.data()), size_(N) {}
  template <class U>
  Span(std::vector<U> &v) noexcept : data_(v.data()), size_(v.size()) {}
  template <class U>
  Span(const std::vector<U> &v) noexcept : data_(v.data()), size_(v.size()) {}
  constexpr T *data() const noexcept { return data_; }
  constexpr std::size_t size() const noexcept { return size_; }
  constexpr T &operator[](std::size_t i) const noexcept { return data_[i]; }

 private:
  T *data_ = nullptr;
  std::size_t size_ = 0;
};
#endif

/// A failed call: its status and the library's message.
class Error : public std::runtime_error {
 public:
  Error(ImpStatus status, const char *message)
      : std::runtime_error(std::string(imp_status_name(status)) + ": " + message),
        status_(status) {}
  ImpStatus status() const noexcept { return status_; }

 private:
  ImpStatus status_;
};

/// Throw `Error` unless `status` is IMP_STATUS_OK.
inline void check(ImpStatus status) {
  if (status != IMP_STATUS_OK) throw Error(status, imp_last_error_message());
}

namespace detail {
template <class T, void (*Free)(T *)>
struct Deleter {
  void operator()(T *p) const noexcept { Free(p); }
};
template <class T, void (*Free)(T *)>
using Handle = std::unique_ptr<T, Deleter<T, Free>>;

template <class T, void (*Free)(T *), class Make>
Handle<T, Free> make(Make &&make_handle) {
  T *raw = nullptr;
  check(make_handle(&raw));
  return Handle<T, Free>(raw);
}

/// A law's parameters as the JSON object its constructor takes back (`read` is its
/// imp_<law>_params; asked for the length first).
template <class H>
std::string params(const H *h, ImpStatus (*read)(const H *, char *, std::size_t, std::size_t *)) {
  std::size_t len = 0;
  check(read(h, nullptr, 0, &len));
  std::string text(len + 1, '\0');
  check(read(h, &text[0], text.size(), &len));
  text.resize(len);
  return text;
}
}  // namespace detail

/// The measured state of one period: `q`, `qd` (nv each) and the measured wrench.
struct State {
  Span<const double> q;
  Span<const double> qd;
  ImpWrench wrench{};

  /// True when `q` and `qd` have the same length (the C struct carries one length for both).
  bool consistent() const noexcept { return q.size() == qd.size(); }
  ImpState c() const noexcept { return ImpState{q.data(), qd.data(), q.size(), wrench}; }
};

/// A robot model from URDF.
class Model {
 public:
  static Model from_urdf_file(const std::string &path, const char *ee_frame = nullptr) {
    return Model(detail::make<ImpModel, imp_model_free>(
        [&](ImpModel **out) { return imp_model_from_urdf_file(path.c_str(), ee_frame, out); }));
  }
  static Model from_urdf_string(std::string_view xml, const char *ee_frame = nullptr) {
    return Model(detail::make<ImpModel, imp_model_free>([&](ImpModel **out) {
      return imp_model_from_urdf_string(xml.data(), xml.size(), ee_frame, out);
    }));
  }
  std::size_t nv() const noexcept { return imp_model_nv(h_.get()); }
  std::size_t frame(const std::string &name) const {
    std::size_t id = 0;
    check(imp_model_frame(h_.get(), name.c_str(), &id));
    return id;
  }
  ImpPose frame_pose(Span<const double> q, std::size_t frame = IMP_EE_FRAME) {
    ImpPose pose{};
    check(imp_model_frame_pose(h_.get(), q.data(), q.size(), frame, &pose));
    return pose;
  }
  void gravity(Span<const double> q, Span<double> tau) {
    if (q.size() != tau.size()) throw Error(IMP_STATUS_DIMENSION_MISMATCH, "q and tau differ");
    check(imp_model_gravity(h_.get(), q.data(), tau.data(), q.size()));
  }
  const ImpModel *get() const noexcept { return h_.get(); }

 private:
  explicit Model(detail::Handle<ImpModel, imp_model_free> h) : h_(std::move(h)) {}
  detail::Handle<ImpModel, imp_model_free> h_;
};

/// What every law offers: one update per period, a reference kept between updates, a
/// payload on its model, reset, and its supervision's watchdog feed and stop.
template <class H, class R, void (*Free)(H *),
          ImpStatus (*Update)(H *, const ImpState *, const R *, double, double *, std::size_t,
                              ImpTorqueParts *),
          ImpStatus (*SetReference)(H *, const R *), ImpStatus (*SetPayload)(H *, const ImpPayload *),
          ImpStatus (*Reset)(H *), ImpStatus (*FeedReference)(H *), ImpStatus (*Stop)(H *)>
class Law {
 public:
  using Reference = R;

  /// One period: `tau` ← the torque towards `reference` (null: the one set_reference set);
  /// `parts`
  /// ← its parts if not null. Allocation-free and noexcept: returns the status
  /// (IMP_STATUS_DIMENSION_MISMATCH, without touching `tau`, when `state.q` and `state.qd`
  /// differ in length: the C call would read `qd` past its end).
  ImpStatus try_update(const State &state, const R *reference, double dt, Span<double> tau,
                       ImpTorqueParts *parts = nullptr) noexcept {
    if (!state.consistent()) return IMP_STATUS_DIMENSION_MISMATCH;
    const ImpState s = state.c();
    return Update(h_.get(), &s, reference, dt, tau.data(), tau.size(), parts);
  }
  /// As try_update, throwing on failure.
  void update(const State &state, const R &reference, double dt, Span<double> tau,
              ImpTorqueParts *parts = nullptr) {
    if (!state.consistent())
      throw Error(IMP_STATUS_DIMENSION_MISMATCH, "state.q and state.qd differ in length");
    check(try_update(state, &reference, dt, tau, parts));
  }
  void set_reference(const R &reference) { check(SetReference(h_.get(), &reference)); }
  void set_payload(const ImpPayload &payload) { check(SetPayload(h_.get(), &payload)); }
  void clear_payload() { check(SetPayload(h_.get(), nullptr)); }
  void reset() { check(Reset(h_.get())); }
  /// A new reference has arrived (restarts the supervision's watchdog clock).
  void feed_reference() { check(FeedReference(h_.get())); }
  /// Begin the supervision's damping-only stop (throws if the law has no supervision).
  void stop() { check(Stop(h_.get())); }
  H *get() noexcept { return h_.get(); }

 protected:
  explicit Law(detail::Handle<H, Free> h) : h_(std::move(h)) {}
  detail::Handle<H, Free> h_;
};

/// Paper S0's Cartesian impedance (optional null-space posture, tank, set-point filter).
class Cartesian
    : public Law<ImpCartesian, ImpPoseReference, imp_cartesian_free, imp_cartesian_update,
                 imp_cartesian_set_reference, imp_cartesian_set_payload, imp_cartesian_reset,
                 imp_cartesian_feed_reference, imp_cartesian_stop> {
 public:
  /// From its parameters as a JSON object (keys: the header's parameter list,
  /// `impedance describe cartesian`), e.g. `{"k_t": 500, "k_o": 30, "joint_damping": 1}`.
  Cartesian(const Model &model, const std::string &params)
      : Law(detail::make<ImpCartesian, imp_cartesian_free>([&](ImpCartesian **out) {
          return imp_cartesian_new(model.get(), params.c_str(), out);
        })) {}
  /// Its parameters now (with run-time changes), as JSON the constructor takes back.
  std::string params() const { return detail::params(h_.get(), imp_cartesian_params); }
  /// Change the running law by name: a JSON object of run-time parameters.
  void set_params(const std::string &changes) { check(imp_cartesian_set_params(get(), changes.c_str())); }
  void set_stiffness(const ImpStiffness &k) { check(imp_cartesian_set_stiffness(get(), &k)); }
  void set_stiffness_frame(const ImpStiffnessFrame &frame, double duration) {
    check(imp_cartesian_set_stiffness_frame(get(), &frame, duration));
  }
  void set_damping(Span<const double> joint_damping, const std::array<double, 6> &cartesian) {
    check(imp_cartesian_set_damping(get(), joint_damping.data(), joint_damping.size(),
                                    cartesian.data()));
  }
  void set_posture(Span<const double> q) {
    check(imp_cartesian_set_posture(get(), q.data(), q.size()));
  }
  double tank_energy() const noexcept { return imp_cartesian_tank_energy(h_.get()); }
};

/// Paper S1's Hogan impedance over inverse dynamics.
class Hogan : public Law<ImpHogan, ImpHoganReference, imp_hogan_free, imp_hogan_update,
                         imp_hogan_set_reference, imp_hogan_set_payload, imp_hogan_reset,
                 imp_hogan_feed_reference, imp_hogan_stop> {
 public:
  /// From its parameters as a JSON object (`impedance describe hogan`).
  Hogan(const Model &model, const std::string &params)
      : Law(detail::make<ImpHogan, imp_hogan_free>(
            [&](ImpHogan **out) { return imp_hogan_new(model.get(), params.c_str(), out); })) {}
  std::string params() const { return detail::params(h_.get(), imp_hogan_params); }
  /// Change the running law by name: a JSON object of run-time parameters.
  void set_params(const std::string &changes) { check(imp_hogan_set_params(get(), changes.c_str())); }
  void set_stiffness(const std::array<double, 6> &k) {
    check(imp_hogan_set_stiffness(get(), k.data()));
  }
};

/// Joint PID with gravity compensation.
class JointPid
    : public Law<ImpJointPid, ImpJointReference, imp_joint_pid_free, imp_joint_pid_update,
                 imp_joint_pid_set_reference, imp_joint_pid_set_payload, imp_joint_pid_reset,
                 imp_joint_pid_feed_reference, imp_joint_pid_stop> {
 public:
  /// From its parameters as a JSON object (`impedance describe joint_pid`).
  JointPid(const Model &model, const std::string &params)
      : Law(detail::make<ImpJointPid, imp_joint_pid_free>([&](ImpJointPid **out) {
          return imp_joint_pid_new(model.get(), params.c_str(), out);
        })) {}
  std::string params() const { return detail::params(h_.get(), imp_joint_pid_params); }
  /// Change the running law by name: a JSON object of run-time parameters.
  void set_params(const std::string &changes) { check(imp_joint_pid_set_params(get(), changes.c_str())); }
  void set_gains(const ImpJointPidGains &gains) { check(imp_joint_pid_set_gains(get(), &gains)); }
};

/// Paper S4's adaptive force tracking.
class AdaptiveForce
    : public Law<ImpAdaptiveForce, ImpForceReference, imp_adaptive_force_free,
                 imp_adaptive_force_update, imp_adaptive_force_set_reference,
                 imp_adaptive_force_set_payload, imp_adaptive_force_reset,
                 imp_adaptive_force_feed_reference, imp_adaptive_force_stop> {
 public:
  /// From its parameters as a JSON object (`impedance describe adaptive`).
  AdaptiveForce(const Model &model, const std::string &params)
      : Law(detail::make<ImpAdaptiveForce, imp_adaptive_force_free>([&](ImpAdaptiveForce **out) {
          return imp_adaptive_force_new(model.get(), params.c_str(), out);
        })) {}
  std::string params() const { return detail::params(h_.get(), imp_adaptive_force_params); }
  /// Change the running law by name: a JSON object of run-time parameters.
  void set_params(const std::string &changes) { check(imp_adaptive_force_set_params(get(), changes.c_str())); }
  void set_hold_pose(const ImpPose &pose) { check(imp_adaptive_force_set_hold_pose(get(), &pose)); }
};

/// A minimum-jerk pose trajectory.
class Trajectory {
 public:
  Trajectory(const ImpPose &start, const ImpPose &goal, double t_start, double t_end)
      : h_(detail::make<ImpTrajectory, imp_trajectory_free>([&](ImpTrajectory **out) {
          return imp_trajectory_new(&start, &goal, t_start, t_end, out);
        })) {}
  ImpPoseReference sample(double t, ImpTwist *acceleration = nullptr) const {
    ImpPoseReference r{};
    check(imp_trajectory_sample(h_.get(), t, &r, acceleration));
    return r;
  }

 private:
  detail::Handle<ImpTrajectory, imp_trajectory_free> h_;
};

/// Our simulator standing in for a robot.
class Sim {
 public:
  /// Paper S0's kinova-wall scene; its task into `*task` if given.
  static Sim kinova_wall(ImpWallTask *task = nullptr) {
    return Sim(detail::make<ImpSim, imp_sim_free>(
        [&](ImpSim **out) { return imp_sim_new_kinova_wall(out, task); }));
  }
  /// A robot alone on a fixed base at `q0`, stepped every `dt` [s] (0: 1 ms).
  static Sim robot(const std::string &urdf_path, Span<const double> q0, double dt = 0.0) {
    return Sim(detail::make<ImpSim, imp_sim_free>([&](ImpSim **out) {
      return imp_sim_new_robot(urdf_path.c_str(), q0.data(), q0.size(), dt, out);
    }));
  }
  std::size_t nv() const noexcept { return imp_sim_nv(h_.get()); }
  double dt() const noexcept { return imp_sim_dt(h_.get()); }
  double time() const noexcept { return imp_sim_time(h_.get()); }
  void read_state(Span<double> q, Span<double> qd, ImpWrench *wrench = nullptr) {
    if (q.size() != qd.size()) throw Error(IMP_STATUS_DIMENSION_MISMATCH, "q and qd differ");
    check(imp_sim_read_state(h_.get(), q.data(), qd.data(), q.size(), wrench));
  }
  void set_torques(Span<const double> tau) {
    check(imp_sim_set_torques(h_.get(), tau.data(), tau.size()));
  }
  void step() { check(imp_sim_step(h_.get())); }
  /// Normal force [N] and penetration [m] of the scene's contact surface.
  std::pair<double, double> contact() const {
    std::pair<double, double> c;
    check(imp_sim_contact(h_.get(), &c.first, &c.second));
    return c;
  }

 private:
  explicit Sim(detail::Handle<ImpSim, imp_sim_free> h) : h_(std::move(h)) {}
  detail::Handle<ImpSim, imp_sim_free> h_;
};

/// A diagonal stiffness: translational [N/m] and rotational [N·m/rad] per axis.
inline ImpStiffness diagonal_stiffness(const std::array<double, 3> &translational,
                                       const std::array<double, 3> &rotational) {
  ImpStiffness k{};
  for (int i = 0; i < 3; ++i) {
    k.translational[4 * i] = translational[i];
    k.rotational[4 * i] = rotational[i];
  }
  return k;
}

}  // namespace impedance

#endif  // IMPEDANCE_HPP
