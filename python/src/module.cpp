// y6sim._core: the compiled half of the Python module y6sim (python/y6sim/__init__.py is the
// other; docs/python.md). Flights run the library's own code paths: `run` and `compare` call
// runAndMeasure and runBatch (study/batch.hpp) as the CLI does, and the step API (Sim, VecSim)
// drives the same closed loop one controller update at a time (SteppedSimulation,
// study/simulation.hpp). Every flight runs with the GIL released; an in-process Python
// controller takes it for each of its updates.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "y6sim/config/config.hpp"
#include "y6sim/model/dynamics.hpp"
#include "y6sim/model/version.hpp"
#include "y6sim/scenario/scenario.hpp"
#include "y6sim/study/batch.hpp"
#include "y6sim/study/metrics.hpp"
#include "y6sim/study/simulation.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace y6sim::python {
namespace {

using ScenarioPtr = std::shared_ptr<const Scenario>;

ControlLevel levelOf(const std::string& name) {
  const std::optional<ControlLevel> l = parseControlLevel(name);
  if (!l) {
    throw std::invalid_argument("action: one of acceleration, attitude_thrust, rates_thrust, thrust_torques, "
                                "rotor_speeds, got " + name);
  }
  return *l;
}

// ---------------------------------------------------------------- actions (docs/python.md, "Actions")

/// The length of an action vector at `level`.
int actionSize(ControlLevel level, int rotors) {
  switch (level) {
    case ControlLevel::kAcceleration: return 3;       // a_x, a_y, a_z (m/s^2, world)
    case ControlLevel::kAttitudeThrust: return 5;     // q_w, q_x, q_y, q_z, T (N)
    case ControlLevel::kRatesThrust: return 4;        // p, q, r (rad/s, body), T (N)
    case ControlLevel::kThrustTorques: return 4;      // T (N), tau_x, tau_y, tau_z (N m, body)
    case ControlLevel::kRotorSpeeds: return rotors;   // Omega_1..N (rad/s)
  }
  return 0;
}

std::vector<std::string> actionNames(ControlLevel level, int rotors) {
  switch (level) {
    case ControlLevel::kAcceleration: return {"a_x", "a_y", "a_z"};
    case ControlLevel::kAttitudeThrust: return {"q_w", "q_x", "q_y", "q_z", "thrust"};
    case ControlLevel::kRatesThrust: return {"rate_x", "rate_y", "rate_z", "thrust"};
    case ControlLevel::kThrustTorques: return {"thrust", "torque_x", "torque_y", "torque_z"};
    case ControlLevel::kRotorSpeeds: {
      std::vector<std::string> n;
      for (int i = 0; i < rotors; ++i) n.push_back("rotor_" + std::to_string(i + 1));
      return n;
    }
  }
  return {};
}

/// The setpoint of an action vector (its length checked by the caller).
ControllerOutput decodeAction(ControlLevel level, const double* a, int rotors) {
  ControllerOutput out;
  switch (level) {
    case ControlLevel::kAcceleration: out.a_des_W = Eigen::Vector3d(a[0], a[1], a[2]); break;
    case ControlLevel::kAttitudeThrust:
      out.q_sp_WB = Eigen::Quaterniond(a[0], a[1], a[2], a[3]).normalized();
      out.thrust_N = a[4];
      break;
    case ControlLevel::kRatesThrust:
      out.rate_sp_B = Eigen::Vector3d(a[0], a[1], a[2]);
      out.thrust_N = a[3];
      break;
    case ControlLevel::kThrustTorques:
      out.thrust_N = a[0];
      out.torque_B = Eigen::Vector3d(a[1], a[2], a[3]);
      break;
    case ControlLevel::kRotorSpeeds: out.omega_cmd_rad_s = Eigen::Map<const Eigen::VectorXd>(a, rotors); break;
  }
  return out;
}

/// The nominal range of each action component (documented; the Sim does not clip).
void actionBounds(ControlLevel level, const ControllerContext& ctx, const VehicleParams& vp,
                  const InnerLoopParams& inner, std::vector<double>& lo, std::vector<double>& hi) {
  lo.clear();
  hi.clear();
  auto add = [&](double l, double h) { lo.push_back(l); hi.push_back(h); };
  switch (level) {
    case ControlLevel::kAcceleration:
      for (int i = 0; i < 3; ++i) add(-2.0 * ctx.gravity_m_s2, 2.0 * ctx.gravity_m_s2);
      break;
    case ControlLevel::kAttitudeThrust:
      for (int i = 0; i < 4; ++i) add(-1.0, 1.0);
      add(ctx.thrust_min_N, ctx.thrust_max_N);
      break;
    case ControlLevel::kRatesThrust:
      for (int i = 0; i < 3; ++i) add(-inner.rate_max_rad_s[i], inner.rate_max_rad_s[i]);
      add(ctx.thrust_min_N, ctx.thrust_max_N);
      break;
    case ControlLevel::kThrustTorques:
      add(ctx.thrust_min_N, ctx.thrust_max_N);
      for (int i = 0; i < 3; ++i) add(-ctx.torque_max_N_m[i], ctx.torque_max_N_m[i]);
      break;
    case ControlLevel::kRotorSpeeds:
      for (int i = 0; i < vp.rotorCount(); ++i) add(vp.rotors[static_cast<std::size_t>(i)].omega_min_rad_s, vp.rotors[static_cast<std::size_t>(i)].omega_max_rad_s);
      break;
  }
}

// ---------------------------------------------------------------- observations

/// The observation vector (docs/python.md, "Observation"): the reference error, the velocity
/// error, the velocity, the reference acceleration, the attitude, the body rates, the heading.
const std::vector<std::string>& observationNames() {
  static const std::vector<std::string> names = {
      "e_x",   "e_y",   "e_z",   "ev_x",    "ev_y",    "ev_z",    "v_x",    "v_y",    "v_z",    "a_ref_x",
      "a_ref_y", "a_ref_z", "q_w", "q_x",   "q_y",     "q_z",     "omega_x", "omega_y", "omega_z", "yaw_ref"};
  return names;
}
constexpr int kObsSize = 20;

void fillObservation(double* o, const Eigen::Vector3d& p, const Eigen::Vector3d& v, const Eigen::Quaterniond& q,
                     const Eigen::Vector3d& omega, const Eigen::Vector3d& p_ref, const Eigen::Vector3d& v_ref,
                     const Eigen::Vector3d& a_ref, double yaw_ref) {
  for (int i = 0; i < 3; ++i) {
    o[i] = p_ref[i] - p[i];
    o[3 + i] = v_ref[i] - v[i];
    o[6 + i] = v[i];
    o[9 + i] = a_ref[i];
    o[16 + i] = omega[i];
  }
  o[12] = q.w();
  o[13] = q.x();
  o[14] = q.y();
  o[15] = q.z();
  o[19] = yaw_ref;
}

// ---------------------------------------------------------------- one environment

/// The controller of a step-API flight: its outputs come from outside (SteppedSimulation::apply);
/// it gives the tilt limit of the shared mapping.
class ActionController final : public Controller {
 public:
  explicit ActionController(double tilt_max_rad) { limits_.tilt_max_rad = tilt_max_rad; }
  ControllerOutput update(const ControllerInput&, double) override { return {}; }
  AttitudeMappingLimits mappingLimits() const override { return limits_; }

 private:
  AttitudeMappingLimits limits_;
};

struct EnvOptions {
  ControlLevel level = ControlLevel::kAcceleration;
  bool truth_observation = false;
  double control_hz = 0.0;  ///< 0: position_hz at the acceleration level, inner_hz below it
  double tilt_max_deg = 50.0;
};

/// What an episode ended with.
struct EpisodeEnd {
  RunStatus status = RunStatus::kCompleted;
  std::string message;
  double t_s = 0.0;
  std::uint64_t seed = 0;
  std::vector<SegmentMetrics> metrics;
};

/// One simulation of the step API: a seed's draw of the scenario flown with actions.
class Env {
 public:
  Env(ScenarioPtr scenario, const EnvOptions& o) : scenario_(std::move(scenario)), o_(o) {
    if (!(o.tilt_max_deg >= 1.0 && o.tilt_max_deg <= 89.0)) {
      throw std::invalid_argument("tilt_max_deg: in [1, 89], got " + std::to_string(o.tilt_max_deg));
    }
    if (o.control_hz < 0.0 || o.control_hz > scenario_->setup.rates.inner_hz) {
      throw std::invalid_argument("control_hz: in (0, rates.inner_hz = " + std::to_string(scenario_->setup.rates.inner_hz) +
                                  "], got " + std::to_string(o.control_hz));
    }
    def_.name = "sim";
    def_.level = o.level;
    const double inner_hz = scenario_->setup.rates.inner_hz;
    const double hz = o.control_hz > 0.0 ? o.control_hz
                      : o.level == ControlLevel::kAcceleration ? scenario_->setup.rates.position_hz
                                                               : inner_hz;
    if (std::abs(hz - std::round(hz)) > 1e-9 * hz) {
      throw std::invalid_argument("control_hz: a whole number of Hz (the loop counts whole inner ticks), got " +
                                  std::to_string(hz));
    }
    control_hz_ = hz;
    def_.rate = hz == inner_hz ? ControlRate::kInner : ControlRate::kPosition;
    const double tilt = o.tilt_max_deg * M_PI / 180.0;
    def_.make = [tilt](const ControllerContext&) { return std::make_unique<ActionController>(tilt); };
  }

  void reset(std::uint64_t seed) {
    sim_.reset();
    result_.reset();
    drawn_ = scenarioForSeed(*scenario_, seed);
    setup_ = measuredSetup(*drawn_, def_.name, seed, false, &def_);
    if (def_.rate == ControlRate::kPosition) setup_.rates.position_hz = control_hz_;
    sim_ = std::make_unique<SteppedSimulation>(setup_);
    seed_ = seed;
    rotors_ = setup_.vehicle.rotorCount();
    advance();
  }

  /// One action (actionSize() values): the flight up to the next controller update.
  void step(const double* action) {
    if (!sim_ || result_) throw std::runtime_error("step: the episode has ended; call reset()");
    for (int i = 0; i < actionSize(o_.level, rotors_); ++i) {
      if (!std::isfinite(action[i])) {
        throw std::invalid_argument("step: the action is not finite: " + actionNames(o_.level, rotors_)[i] + " = " +
                                    std::to_string(action[i]));
      }
    }
    sim_->apply(decodeAction(o_.level, action, rotors_));
    advance();
  }

  const double* observation() const { return obs_; }
  double reward() const { return reward_; }
  bool terminated() const { return result_ && result_->status != RunStatus::kCompleted; }
  bool truncated() const { return result_ && result_->status == RunStatus::kCompleted; }
  bool done() const { return result_.has_value(); }
  double time() const { return sim_ ? sim_->time() : 0.0; }
  int rotors() const { return rotors_; }
  double controlHz() const { return control_hz_; }
  ControlLevel level() const { return o_.level; }
  const SteppedSimulation* sim() const { return sim_.get(); }
  const SimulationSetup& setup() const { return setup_; }

  EpisodeEnd end() const {
    EpisodeEnd e;
    if (!result_) return e;
    e.status = result_->status;
    e.message = result_->message;
    e.t_s = result_->end_time_s;
    e.seed = seed_;
    e.metrics = result_->metrics;
    return e;
  }
  /// The metrics JSON of the ended episode (metricsJson, as `y6sim run` writes it).
  std::string json() const {
    if (!result_) throw std::runtime_error("json: the episode has not ended");
    return metricsJson(recordOf(*scenario_, *drawn_, setup_, def_.name, *result_));
  }

 private:
  void advance() {
    if (sim_->next()) {
      const ControllerInput& in = sim_->input();
      if (o_.truth_observation) {
        const StateVector& x = sim_->truth();
        fillObservation(obs_, x.segment<3>(sx::kP), x.segment<3>(sx::kV), quaternionOf(x).normalized(),
                        x.segment<3>(sx::kOmega), in.p_ref_W, in.v_ref_W, in.a_ref_W, in.yaw_ref_rad);
      } else {
        fillObservation(obs_, in.p_W, in.v_W, in.q_WB, in.omega_B, in.p_ref_W, in.v_ref_W, in.a_ref_W, in.yaw_ref_rad);
      }
    } else {
      const ReferenceSample& ref = sim_->reference();
      if (o_.truth_observation) {
        const StateVector& x = sim_->truth();
        fillObservation(obs_, x.segment<3>(sx::kP), x.segment<3>(sx::kV), quaternionOf(x).normalized(),
                        x.segment<3>(sx::kOmega), ref.p_W, ref.v_W, ref.a_W, ref.yaw_rad);
      } else {
        const EstimatedState& est = sim_->estimate();
        fillObservation(obs_, est.p_W, est.v_W, est.q_WB, est.omega_B, ref.p_W, ref.v_W, ref.a_W, ref.yaw_rad);
      }
    }
    // Reward: minus the truth's distance to the reference at the tick reached (m).
    reward_ = -(sim_->reference().p_W - Eigen::Vector3d(sim_->truth().segment<3>(sx::kP))).norm();
    if (sim_->ended()) result_ = sim_->finish();
  }

  ScenarioPtr scenario_;
  EnvOptions o_;
  ControllerDefinition def_;
  double control_hz_ = 0.0;
  std::optional<Scenario> drawn_;
  SimulationSetup setup_;
  std::unique_ptr<SteppedSimulation> sim_;
  std::optional<RunResult> result_;
  std::uint64_t seed_ = 0;
  int rotors_ = 0;
  double obs_[kObsSize] = {};
  double reward_ = 0.0;
};

// ---------------------------------------------------------------- Python conversions

py::dict metricsDict(const std::vector<SegmentMetrics>& metrics) {
  py::dict d;
  for (const SegmentMetrics& s : metrics) {
    py::dict m;
    for (const auto& def : reportedMetricDefinitions()) m[py::str(def.name)] = metricValue(s.m, def.name);
    d[py::str(s.segment)] = m;
  }
  return d;
}

py::dict endInfo(const EpisodeEnd& e) {
  py::dict d;
  d["status"] = toString(e.status);
  d["message"] = e.message;
  d["t"] = e.t_s;
  d["seed"] = e.seed;
  d["metrics"] = metricsDict(e.metrics);
  return d;
}

py::array_t<double> vectorArray(const double* v, py::ssize_t n) {
  py::array_t<double> a(n);
  std::copy(v, v + n, a.mutable_data());
  return a;
}

std::vector<double> toVector(const py::handle& h) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(h);
  if (!a) throw std::invalid_argument("expected a sequence of numbers");
  return std::vector<double>(a.data(), a.data() + a.size());
}

// ---------------------------------------------------------------- in-process Python controllers

/// A Python object held from C++ threads: copied and destroyed without the GIL (shared_ptr),
/// released with it.
struct PyHandle {
  py::object obj;
  explicit PyHandle(py::object o) : obj(std::move(o)) {}
  ~PyHandle() {
    py::gil_scoped_acquire gil;
    obj = py::object();
  }
};

/// What a Python controller's update(inp) reads.
struct PyInput {
  ControllerInput in;
  double dt = 0.0;
};

/// A Python object with `update(inp) -> action` (the action vector of its level) flown as a
/// controller. Its exceptions and non-finite or misshapen outputs end the run with status
/// controller_error (Controller::failure).
class PyController final : public Controller {
 public:
  PyController(std::shared_ptr<PyHandle> obj, ControlLevel level, int rotors, double tilt_rad)
      : obj_(std::move(obj)), level_(level), rotors_(rotors) {
    limits_.tilt_max_rad = tilt_rad;
  }
  ControllerOutput update(const ControllerInput& in, double dt) override {
    ControllerOutput out;
    if (!failure_.empty()) return out;
    py::gil_scoped_acquire gil;
    try {
      const py::object r = obj_->obj.attr("update")(PyInput{in, dt});
      const std::vector<double> a = toVector(r);
      const int n = actionSize(level_, rotors_);
      if (static_cast<int>(a.size()) != n) {
        failure_ = "python controller: update returned " + std::to_string(a.size()) + " values, the level " +
                   toString(level_) + " takes " + std::to_string(n);
        return out;
      }
      for (double v : a) {
        if (!std::isfinite(v)) {
          failure_ = "python controller: update returned a value that is not finite at t = " + std::to_string(in.t_s) + " s";
          return out;
        }
      }
      out = decodeAction(level_, a.data(), rotors_);
    } catch (py::error_already_set& e) {
      failure_ = std::string("python controller: ") + e.what();
    } catch (const std::exception& e) {
      failure_ = std::string("python controller: ") + e.what();
    }
    return out;
  }
  AttitudeMappingLimits mappingLimits() const override { return limits_; }
  const std::string* failure() const override { return failure_.empty() ? nullptr : &failure_; }

 private:
  std::shared_ptr<PyHandle> obj_;
  ControlLevel level_;
  int rotors_;
  AttitudeMappingLimits limits_;
  std::string failure_;
};

/// The definition of a Python controller object: level, rate and tilt limit from its attributes
/// (`level`, default acceleration; `rate`, default position; `tilt_max_deg`, default 50); each
/// run flies a copy.deepcopy of the object, after its `reset(context)` when it has one.
ControllerDefinition pythonDefinition(const py::object& obj, const std::string& name) {
  ControllerDefinition d;
  d.name = name;
  d.level = levelOf(py::str(py::getattr(obj, "level", py::str("acceleration"))));
  const std::string rate = py::str(py::getattr(obj, "rate", py::str("position")));
  const std::optional<ControlRate> r = parseControlRate(rate);
  if (!r) throw std::invalid_argument("controller rate: position or inner, got " + rate);
  d.rate = *r;
  const double tilt_deg = py::float_(py::getattr(obj, "tilt_max_deg", py::float_(50.0)));
  if (!(tilt_deg >= 1.0 && tilt_deg <= 89.0)) throw std::invalid_argument("controller tilt_max_deg: in [1, 89]");
  if (!py::hasattr(obj, "update")) throw std::invalid_argument("controller: the object has no update(inp) method");
  d.external = "python: " + std::string(py::str(py::type::of(obj).attr("__qualname__")));
  auto proto = std::make_shared<PyHandle>(obj);
  const ControlLevel level = d.level;
  const double tilt = tilt_deg * M_PI / 180.0;
  d.make = [proto, level, tilt](const ControllerContext& ctx) -> std::unique_ptr<Controller> {
    py::gil_scoped_acquire gil;
    py::object copy = py::module_::import("copy").attr("deepcopy")(proto->obj);
    if (py::hasattr(copy, "reset")) {
      py::dict c;
      c["mass_kg"] = ctx.mass_kg;
      c["gravity_m_s2"] = ctx.gravity_m_s2;
      c["inertia_kg_m2"] = std::vector<double>(ctx.inertia_kg_m2.data(), ctx.inertia_kg_m2.data() + 3);
      c["rotor_count"] = ctx.rotor_count;
      c["thrust_min_N"] = ctx.thrust_min_N;
      c["thrust_max_N"] = ctx.thrust_max_N;
      c["torque_max_N_m"] = std::vector<double>(ctx.torque_max_N_m.data(), ctx.torque_max_N_m.data() + 3);
      c["inner_hz"] = ctx.inner_hz;
      c["position_hz"] = ctx.position_hz;
      c["seed"] = ctx.seed;
      c["scenario"] = ctx.scenario;
      copy.attr("reset")(c);
    }
    return std::make_unique<PyController>(std::make_shared<PyHandle>(copy), level, ctx.rotor_count, tilt);
  };
  return d;
}

// ---------------------------------------------------------------- a pool of threads for VecSim

/// `threads` threads (the caller's among them) sharing f(0) .. f(n - 1). The indices are cut into
/// one contiguous part per thread and each thread works through its own part first, so that an
/// environment is stepped by the same thread step after step (its state stays in that core's
/// cache, as a flight of the C++ batch stays on its thread) and the threads do not write the
/// same cache lines; a thread that has finished its part takes the indices still untaken in the
/// others'. The caller never waits for a thread the system has not woken yet: it takes the whole
/// of a sleeping thread's part itself, waits only for the indices taken by others to finish, and
/// a thread that wakes after the work is all taken goes back to sleep.
class Pool {
 public:
  explicit Pool(unsigned threads) : n_(std::max(1u, threads)), parts_(new Part[n_]) {
    for (unsigned w = 1; w < n_; ++w) workers_.emplace_back([this, w] { loop(w); });
  }
  ~Pool() {
    {
      std::lock_guard<std::mutex> l(m_);
      quit_ = true;
    }
    go_.notify_all();
    for (auto& t : workers_) t.join();
  }
  unsigned size() const { return n_; }

  void run(std::size_t n, const std::function<void(std::size_t)>& f) {
    f_ = &f;
    done_.store(0, std::memory_order_relaxed);
    for (unsigned p = 0; p < n_; ++p) {
      parts_[p].next.store(n * p / n_, std::memory_order_relaxed);
      parts_[p].end = n * (p + 1) / n_;
    }
    if (n_ > 1) {
      {
        std::lock_guard<std::mutex> l(m_);  // publishes the parts to the workers
        open_ = true;
        ++generation_;
      }
      go_.notify_all();
    }
    work(0);
    while (done_.load(std::memory_order_acquire) < n) std::this_thread::yield();
    if (n_ > 1) {
      {
        std::lock_guard<std::mutex> l(m_);
        open_ = false;  // no worker joins any more
      }
      // The workers still inside work() have found nothing left to take: they leave at once.
      // Spinning (not a condition variable) keeps a futex round trip off every step.
      while (active_.load(std::memory_order_acquire) != 0) std::this_thread::yield();
    }
  }

 private:
  /// One thread's share: the indices [next, end) not yet taken (next only grows).
  struct alignas(64) Part {
    std::atomic<std::size_t> next{0};
    std::size_t end = 0;
  };
  /// Thread `self`'s part, then whatever is left of the others'.
  void work(unsigned self) {
    std::size_t count = 0;
    for (unsigned k = 0; k < n_; ++k) {
      Part& p = parts_[(self + k) % n_];
      for (std::size_t i = p.next.fetch_add(1, std::memory_order_relaxed); i < p.end;
           i = p.next.fetch_add(1, std::memory_order_relaxed)) {
        (*f_)(i);
        ++count;
      }
    }
    if (count > 0) done_.fetch_add(count, std::memory_order_release);
  }
  void loop(unsigned self) {
    std::uint64_t seen = 0;
    for (;;) {
      // The next step usually comes within microseconds (the caller's Python between two
      // step() calls): spin a little before sleeping, so that it finds this thread awake.
      const auto spin_until = std::chrono::steady_clock::now() + std::chrono::microseconds(200);
      for (int k = 0; generation_.load(std::memory_order_acquire) == seen; ++k) {
        if ((k & 63) == 0 && std::chrono::steady_clock::now() > spin_until) break;
        std::this_thread::yield();
      }
      {
        std::unique_lock<std::mutex> l(m_);
        go_.wait(l, [&] { return quit_ || generation_.load() != seen; });
        if (quit_) return;
        seen = generation_;
        if (!open_) continue;
        active_.fetch_add(1, std::memory_order_relaxed);  // under m_: before run() can close the work
      }
      work(self);
      active_.fetch_sub(1, std::memory_order_release);
    }
  }
  unsigned n_;
  std::unique_ptr<Part[]> parts_;  ///< one per thread; set by run() before the work is opened
  const std::function<void(std::size_t)>* f_ = nullptr;
  alignas(64) std::atomic<std::size_t> done_{0};  ///< indices finished
  std::vector<std::thread> workers_;
  std::mutex m_;
  std::condition_variable go_;
  bool open_ = false;        ///< work under way (workers may join it); guarded by m_
  std::atomic<unsigned> active_{0};  ///< workers inside work(); incremented under m_ while open_
  std::atomic<std::uint64_t> generation_{0};  ///< written under m_, read by the spinning workers
  bool quit_ = false;
};

// ---------------------------------------------------------------- Sim

EnvOptions envOptions(const std::string& action, const std::string& observation, std::optional<double> control_hz,
                      double tilt_max_deg) {
  EnvOptions o;
  o.level = levelOf(action);
  if (observation != "estimate" && observation != "truth") {
    throw std::invalid_argument("observation: estimate or truth, got " + observation);
  }
  o.truth_observation = observation == "truth";
  o.control_hz = control_hz.value_or(0.0);
  if (control_hz && !(*control_hz > 0.0)) throw std::invalid_argument("control_hz: > 0");
  o.tilt_max_deg = tilt_max_deg;
  return o;
}

class Sim {
 public:
  Sim(ScenarioPtr sc, std::optional<std::uint64_t> seed, const std::string& action, const std::string& observation,
      std::optional<double> control_hz, double tilt_max_deg, py::object reward)
      : scenario_(sc), env_(sc, envOptions(action, observation, control_hz, tilt_max_deg)),
        seed_(seed.value_or(sc->seed)), reward_(std::move(reward)) {}

  py::tuple reset(std::optional<std::uint64_t> seed) {
    if (seed) seed_ = *seed;
    {
      py::gil_scoped_release nogil;
      env_.reset(seed_);
    }
    ++seed_;  // a reset without a seed flies the next one
    py::dict info;
    info["seed"] = seed_ - 1;
    return py::make_tuple(vectorArray(env_.observation(), kObsSize), info);
  }

  py::tuple step(const py::array_t<double, py::array::c_style | py::array::forcecast>& action) {
    const int n = actionSize(env_.level(), env_.rotors());
    if (action.size() != n) {
      throw std::invalid_argument("step: the action has " + std::to_string(action.size()) + " values, " +
                                  toString(env_.level()) + " takes " + std::to_string(n));
    }
    env_.step(action.data());
    py::array_t<double> obs = vectorArray(env_.observation(), kObsSize);
    py::dict info;
    if (env_.done()) info = endInfo(env_.end());
    double reward = env_.reward();
    if (!reward_.is_none()) reward = py::float_(reward_(obs, action, info));
    return py::make_tuple(std::move(obs), reward, env_.terminated(), env_.truncated(), std::move(info));
  }

  Env& env() { return env_; }
  ScenarioPtr scenario() const { return scenario_; }

 private:
  ScenarioPtr scenario_;
  Env env_;
  std::uint64_t seed_;
  py::object reward_;
};

// ---------------------------------------------------------------- VecSim

class VecSim {
 public:
  VecSim(ScenarioPtr sc, std::size_t n, std::optional<std::uint64_t> seed, const std::string& action,
         const std::string& observation, std::optional<double> control_hz, double tilt_max_deg, unsigned threads,
         bool copy)
      : scenario_(sc), base_seed_(seed.value_or(sc->seed)), copy_(copy),
        pool_(threads == 0 ? std::max(1u, std::thread::hardware_concurrency()) : threads) {
    if (n == 0) throw std::invalid_argument("VecSim: n >= 1");
    const EnvOptions o = envOptions(action, observation, control_hz, tilt_max_deg);
    for (std::size_t i = 0; i < n; ++i) envs_.push_back(std::make_unique<Env>(sc, o));
    episodes_.assign(n, 0);
    errors_.resize(n);
    final_obs_.resize(n * kObsSize);
    ends_.resize(n);
    done_.assign(n, 0);
  }

  std::size_t size() const { return envs_.size(); }
  unsigned threads() const { return pool_.size(); }
  bool copy() const { return copy_; }

  /// Env i's e-th episode flies seed base + i + e n: the first episodes fly base .. base + n - 1.
  std::uint64_t seedOf(std::size_t i) const { return base_seed_ + i + episodes_[i] * envs_.size(); }

  py::tuple reset(std::optional<std::uint64_t> seed) {
    if (seed) base_seed_ = *seed;
    std::fill(episodes_.begin(), episodes_.end(), 0);
    const std::size_t n = envs_.size();
    py::array_t<double> obs = outputs().obs;
    double* o = obs.mutable_data();
    {
      py::gil_scoped_release nogil;
      parallel([&](std::size_t i) {
        envs_[i]->reset(seedOf(i));
        std::copy(envs_[i]->observation(), envs_[i]->observation() + kObsSize, o + i * kObsSize);
      });
    }
    py::array_t<std::uint64_t> seeds(static_cast<py::ssize_t>(n));
    for (std::size_t i = 0; i < n; ++i) seeds.mutable_data()[i] = seedOf(i);
    py::dict info;
    info["seed"] = seeds;
    return py::make_tuple(obs, info);
  }

  py::tuple step(const py::array_t<double, py::array::c_style | py::array::forcecast>& actions) {
    const std::size_t n = envs_.size();
    const int k = actionSize(envs_[0]->level(), envs_[0]->rotors());
    if (actions.ndim() != 2 || actions.shape(0) != static_cast<py::ssize_t>(n) || actions.shape(1) != k) {
      throw std::invalid_argument("step: actions of shape (" + std::to_string(n) + ", " + std::to_string(k) + ") expected");
    }
    const double* a = actions.data();
    Outputs out = outputs();
    double* o = out.obs.mutable_data();
    double* r = out.rew.mutable_data();
    bool* te = out.term.mutable_data();
    bool* tr = out.trunc.mutable_data();
    std::fill(done_.begin(), done_.end(), 0);
    {
      py::gil_scoped_release nogil;
      parallel([&](std::size_t i) {
        Env& e = *envs_[i];
        e.step(a + i * k);
        r[i] = e.reward();
        te[i] = e.terminated();
        tr[i] = e.truncated();
        if (e.done()) {
          // Gymnasium's vector semantics: the final observation goes into info, the env is reset
          // at once and the observation returned is the new episode's first.
          done_[i] = 1;
          std::copy(e.observation(), e.observation() + kObsSize, final_obs_.data() + i * kObsSize);
          ends_[i] = e.end();
          ++episodes_[i];
          e.reset(seedOf(i));
        }
        std::copy(e.observation(), e.observation() + kObsSize, o + i * kObsSize);
      });
    }
    py::dict info;
    if (std::any_of(done_.begin(), done_.end(), [](char d) { return d != 0; })) {
      // Object arrays of n entries: the final observation (and info) of each env that ended, None
      // for the others (Gymnasium 0.29's layout, with the boolean masks).
      py::module_ np = py::module_::import("numpy");
      py::object final_obs = np.attr("empty")(n, "dtype"_a = "object");
      py::object final_info = np.attr("empty")(n, "dtype"_a = "object");
      py::array_t<bool> mask(static_cast<py::ssize_t>(n));
      for (std::size_t i = 0; i < n; ++i) {
        mask.mutable_data()[i] = done_[i] != 0;
        if (done_[i]) {
          final_obs[py::int_(i)] = vectorArray(final_obs_.data() + i * kObsSize, kObsSize);
          final_info[py::int_(i)] = endInfo(ends_[i]);
        }
      }
      info["final_observation"] = final_obs;
      info["_final_observation"] = mask;
      info["final_info"] = final_info;
      info["_final_info"] = mask;
    }
    return py::make_tuple(out.obs, out.rew, out.term, out.trunc, info);
  }

  Env& env(std::size_t i) { return *envs_.at(i); }

 private:
  /// The arrays step() and reset() return: new ones with copy (the caller keeps them), else the
  /// same ones at every call, allocated once and overwritten (Gymnasium's vector `copy=False`).
  struct Outputs {
    py::array_t<double> obs, rew;
    py::array_t<bool> term, trunc;
  };
  Outputs outputs() {
    const auto n = static_cast<py::ssize_t>(envs_.size());
    auto make = [n] {
      return Outputs{py::array_t<double>({n, static_cast<py::ssize_t>(kObsSize)}), py::array_t<double>(n),
                     py::array_t<bool>(n), py::array_t<bool>(n)};
    };
    if (copy_) return make();
    if (!kept_) kept_ = make();
    return *kept_;
  }

  /// f(i) for every env on the pool (each env's numbers do not depend on the thread that steps
  /// it); the first exception, by env index, is rethrown.
  void parallel(const std::function<void(std::size_t)>& f) {
    std::fill(errors_.begin(), errors_.end(), nullptr);
    pool_.run(envs_.size(), [&](std::size_t i) {
      try {
        f(i);
      } catch (...) {
        errors_[i] = std::current_exception();
      }
    });
    for (const auto& e : errors_) {
      if (e) std::rethrow_exception(e);
    }
  }

  ScenarioPtr scenario_;
  std::uint64_t base_seed_;
  std::vector<std::unique_ptr<Env>> envs_;
  std::vector<std::uint64_t> episodes_;
  std::vector<std::exception_ptr> errors_;
  std::vector<double> final_obs_;
  std::vector<EpisodeEnd> ends_;
  std::vector<char> done_;
  bool copy_;
  std::optional<Outputs> kept_;  ///< the arrays returned without copy (created at first use)
  Pool pool_;
};

// ---------------------------------------------------------------- run and compare

/// A controller argument: a name of the scenario's set (or None: its first) or a Python object.
struct ControllerArg {
  std::string name;
  std::optional<ControllerDefinition> definition;
};

ControllerArg controllerArg(const Scenario& sc, const py::object& c) {
  ControllerArg a;
  if (c.is_none()) {
    a.name = sc.controllers.front();
  } else if (py::isinstance<py::str>(c)) {
    a.name = py::str(c);
  } else {
    const std::string name = py::str(py::getattr(c, "name", py::type::of(c).attr("__name__")));
    a.name = name;
    a.definition = pythonDefinition(c, name);
  }
  if (!a.definition) setupFor(sc, a.name, 0);  // an unknown name fails before flying, as `run` does
  return a;
}

py::dict runToDict(const RunRecord& r, RunResult* run) {
  py::dict d;
  d["json"] = metricsJson(r);
  d["status"] = toString(r.status);
  d["message"] = r.message;
  d["end_time_s"] = r.end_time_s;
  d["metrics"] = metricsDict(r.metrics);
  py::dict internals;  // the controller's internal signals at the end (the run JSON's final_internals)
  for (const auto& [name, value] : r.final_internals) internals[py::str(name)] = value;
  d["final_internals"] = internals;
  d["controller_ms_per_update"] = r.controller_ms_per_update;
  d["wall_s"] = r.wall_s;
  if (run) {
    const TimeSeries& s = run->series;
    d["columns"] = s.columns;
    // One copy from the rows into a (rows, columns) array; the columns are views of it.
    py::array_t<double> a({static_cast<py::ssize_t>(s.rows.size()), static_cast<py::ssize_t>(s.columns.size())});
    double* p = a.mutable_data();
    for (const auto& row : s.rows) p = std::copy(row.begin(), row.end(), p);
    d["series"] = a;
  }
  return d;
}

py::dict run(const ScenarioPtr& sc, const py::object& controller, std::optional<std::uint64_t> seed, bool series) {
  const ControllerArg c = controllerArg(*sc, controller);
  const std::uint64_t s = seed.value_or(sc->seed);
  RunResult result;
  RunRecord r;
  {
    py::gil_scoped_release nogil;
    r = runAndMeasure(*sc, c.name, s, series ? &result : nullptr, series, c.definition ? &*c.definition : nullptr);
  }
  return runToDict(r, series ? &result : nullptr);
}

/// The batch of `compare`: scenario, then controller, then seed, on `jobs` threads; one metrics
/// JSON per run, in that order.
std::vector<std::string> compare(const std::vector<ScenarioPtr>& scenarios, const py::list& controllers,
                                 const std::vector<std::uint64_t>& seeds, unsigned jobs) {
  std::vector<std::vector<ControllerArg>> args;
  std::vector<BatchJob> batch;
  args.reserve(scenarios.size());
  for (const ScenarioPtr& sc : scenarios) {
    std::vector<ControllerArg> list;
    if (controllers.empty()) {
      for (const std::string& c : sc->controllers) list.push_back(controllerArg(*sc, py::str(c)));
    } else {
      for (const py::handle& c : controllers) list.push_back(controllerArg(*sc, py::reinterpret_borrow<py::object>(c)));
    }
    args.push_back(std::move(list));
  }
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    const std::vector<std::uint64_t> ss = seeds.empty() ? std::vector<std::uint64_t>{scenarios[i]->seed} : seeds;
    for (const ControllerArg& c : args[i]) {
      for (std::uint64_t s : ss) {
        BatchJob j;
        j.scenario = scenarios[i].get();
        j.controller = c.name;
        j.seed = s;
        j.index = batch.size();
        j.definition = c.definition ? &*c.definition : nullptr;
        batch.push_back(std::move(j));
      }
    }
  }
  std::vector<RunRecord> records;
  {
    py::gil_scoped_release nogil;
    records = runBatch(batch, jobs);
  }
  std::vector<std::string> out;
  for (const RunRecord& r : records) out.push_back(metricsJson(r));
  return out;
}

}  // namespace
}  // namespace y6sim::python

PYBIND11_MODULE(_core, m) {
  using namespace y6sim;
  using namespace y6sim::python;
  using namespace pybind11::literals;
  m.doc() = "y6sim's compiled core (docs/python.md)";
  m.attr("__version__") = Y6SIM_VERSION;
  m.attr("build_id") = buildId();
  py::register_exception<ConfigError>(m, "ConfigError", PyExc_ValueError);

  py::class_<Scenario, std::shared_ptr<Scenario>>(m, "Scenario")
      .def_readonly("name", &Scenario::name)
      .def_readonly("file", &Scenario::file)
      .def_readonly("description", &Scenario::description)
      .def_readonly("seed", &Scenario::seed)
      .def_readonly("controllers", &Scenario::controllers)
      .def_property_readonly("random", &Scenario::random)
      .def_property_readonly("parameters", [](const Scenario& s) {
        std::vector<std::string> k;
        for (const auto& p : s.parameters) k.push_back(p.key_path);
        return k;
      })
      .def_property_readonly("duration_s", [](const Scenario& s) {
        return s.setup.duration_s >= 0.0 ? s.setup.duration_s : s.setup.trajectory->duration_s();
      })
      .def_property_readonly("inner_hz", [](const Scenario& s) { return s.setup.rates.inner_hz; })
      .def_property_readonly("position_hz", [](const Scenario& s) { return s.setup.rates.position_hz; })
      .def("__repr__", [](const Scenario& s) { return "<y6sim.Scenario " + s.name + " (" + s.file + ")>"; });

  m.def("_load",
        [](const std::string& path, const std::vector<std::pair<std::string, std::string>>& sets,
           const std::vector<std::string>& includes) {
          std::vector<ConfigOverride> o;
          for (const auto& [k, v] : sets) o.push_back({k, v});
          py::gil_scoped_release nogil;
          return std::make_shared<Scenario>(loadScenario(path, o, includes));
        },
        "path"_a, "sets"_a, "includes"_a);
  m.def("_run", [](std::shared_ptr<Scenario> sc, const py::object& c, std::optional<std::uint64_t> seed, bool series) {
          return run(sc, c, seed, series);
        }, "scenario"_a, "controller"_a, "seed"_a, "series"_a);
  m.def("_compare", [](const std::vector<std::shared_ptr<Scenario>>& scs, const py::list& controllers,
                       const std::vector<std::uint64_t>& seeds, unsigned jobs) {
          std::vector<ScenarioPtr> s(scs.begin(), scs.end());
          return compare(s, controllers, seeds, jobs);
        }, "scenarios"_a, "controllers"_a, "seeds"_a, "jobs"_a);
  m.attr("observation_names") = observationNames();

  py::class_<PyInput>(m, "ControllerInput", "What an in-process controller's update(inp) reads (docs/python.md)")
      .def_property_readonly("t", [](const PyInput& i) { return i.in.t_s; })
      .def_property_readonly("dt", [](const PyInput& i) { return i.dt; })
      .def_property_readonly("p", [](const PyInput& i) { return vectorArray(i.in.p_W.data(), 3); })
      .def_property_readonly("v", [](const PyInput& i) { return vectorArray(i.in.v_W.data(), 3); })
      .def_property_readonly("q", [](const PyInput& i) {
        const double q[4] = {i.in.q_WB.w(), i.in.q_WB.x(), i.in.q_WB.y(), i.in.q_WB.z()};
        return vectorArray(q, 4);
      })
      .def_property_readonly("omega", [](const PyInput& i) { return vectorArray(i.in.omega_B.data(), 3); })
      .def_property_readonly("specific_force", [](const PyInput& i) { return vectorArray(i.in.specific_force_B.data(), 3); })
      .def_property_readonly("rotor_speeds", [](const PyInput& i) {
        return vectorArray(i.in.rotor_speeds_rad_s.data(), i.in.rotor_speeds_rad_s.size());
      })
      .def_property_readonly("rotor_health", [](const PyInput& i) {
        return vectorArray(i.in.rotor_health.data(), i.in.rotor_health.size());
      })
      .def_property_readonly("p_ref", [](const PyInput& i) { return vectorArray(i.in.p_ref_W.data(), 3); })
      .def_property_readonly("v_ref", [](const PyInput& i) { return vectorArray(i.in.v_ref_W.data(), 3); })
      .def_property_readonly("a_ref", [](const PyInput& i) { return vectorArray(i.in.a_ref_W.data(), 3); })
      .def_property_readonly("j_ref", [](const PyInput& i) { return vectorArray(i.in.j_ref_W.data(), 3); })
      .def_property_readonly("yaw_ref", [](const PyInput& i) { return i.in.yaw_ref_rad; });

  auto spaceInfo = [](Env& e) {
    std::vector<double> lo, hi;
    // The bounds need a flight's context: a throwaway reset at the scenario's seed when none ran.
    actionBounds(e.level(), e.sim()->context(), e.setup().vehicle, e.setup().inner_loop, lo, hi);
    return py::make_tuple(lo, hi);
  };

  py::class_<Sim>(m, "Sim")
      .def(py::init<ScenarioPtr, std::optional<std::uint64_t>, const std::string&, const std::string&,
                    std::optional<double>, double, py::object>(),
           "scenario"_a, "seed"_a = py::none(), "action"_a = "acceleration", "observation"_a = "estimate",
           "control_hz"_a = py::none(), "tilt_max_deg"_a = 50.0, "reward"_a = py::none())
      .def("reset", &Sim::reset, "seed"_a = py::none())
      .def("step", &Sim::step, "action"_a)
      .def_property_readonly("observation_names", [](const Sim&) { return observationNames(); })
      .def_property_readonly("action_names", [](Sim& s) { return actionNames(s.env().level(), s.env().rotors()); })
      .def_property_readonly("action_size", [](Sim& s) { return actionSize(s.env().level(), s.env().rotors()); })
      .def_property_readonly("control_hz", [](Sim& s) { return s.env().controlHz(); })
      .def_property_readonly("action_bounds", [spaceInfo](Sim& s) {
        if (!s.env().sim()) throw std::runtime_error("action_bounds: call reset() first");
        return spaceInfo(s.env());
      })
      .def_property_readonly("time", [](Sim& s) { return s.env().time(); })
      .def_property_readonly("done", [](Sim& s) { return s.env().done(); })
      .def_property_readonly("truth_position", [](Sim& s) {
        if (!s.env().sim()) throw std::runtime_error("truth_position: call reset() first");
        return vectorArray(s.env().sim()->truth().data() + sx::kP, 3);
      })
      .def("json", [](Sim& s) { return s.env().json(); },
           "The ended episode's metrics JSON (as `y6sim run` writes it)");

  py::class_<VecSim>(m, "VecSim")
      .def(py::init<ScenarioPtr, std::size_t, std::optional<std::uint64_t>, const std::string&, const std::string&,
                    std::optional<double>, double, unsigned, bool>(),
           "scenario"_a, "n"_a, "seed"_a = py::none(), "action"_a = "acceleration", "observation"_a = "estimate",
           "control_hz"_a = py::none(), "tilt_max_deg"_a = 50.0, "threads"_a = 0, "copy"_a = true)
      .def("reset", &VecSim::reset, "seed"_a = py::none())
      .def("step", &VecSim::step, "actions"_a)
      .def_property_readonly("num_envs", &VecSim::size)
      .def_property_readonly("threads", &VecSim::threads)
      .def_property_readonly("copy", &VecSim::copy)
      .def_property_readonly("observation_names", [](const VecSim&) { return observationNames(); })
      .def_property_readonly("action_size", [](VecSim& v) { return actionSize(v.env(0).level(), v.env(0).rotors()); })
      .def_property_readonly("action_names", [](VecSim& v) { return actionNames(v.env(0).level(), v.env(0).rotors()); })
      .def_property_readonly("control_hz", [](VecSim& v) { return v.env(0).controlHz(); })
      .def_property_readonly("action_bounds", [spaceInfo](VecSim& v) {
        if (!v.env(0).sim()) throw std::runtime_error("action_bounds: call reset() first");
        return spaceInfo(v.env(0));
      });
}
