// The external-process route (control/external.hpp; protocol: docs/external_controllers.md).
//
// Transport: a Unix stream socket pair; the process gets its end as file descriptor 3 (and the
// environment variables Y6SIM_CONTROLLER_FD=3 and Y6SIM_FRAMING), stdin from /dev/null and its
// stdout sent to y6sim's stderr, so a stray print never reaches the channel. It runs in its own
// process group (a Ctrl-C of y6sim does not reach it) and in the folder of the defining file.
// Writes use MSG_NOSIGNAL, so a dead process is an error return, not a SIGPIPE.
//
// Framing. binary: every message is a little-endian uint32 byte count, then that many bytes: a
// kind byte, then the body ('J' JSON text, 'T' tick: float64 values, 'U' reply: float64
// values, 'E' error: UTF-8 text). json: every message is one line of JSON. The measurement
// that chose binary as the default is in docs/external_controllers.md ("Framing").
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <list>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "y6sim/control/external.hpp"
#include "y6sim/model/number_format.hpp"
#include "y6sim/model/units.hpp"

extern char** environ;

namespace y6sim {
namespace {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the binary framing is little-endian");

constexpr int kChildFd = 3;                    ///< the channel's descriptor in the process
constexpr std::uint32_t kMaxMessageBytes = 1u << 20;  ///< a longer reply is garbage

/// Number of output values of a level in a tick reply (before the internal signals).
int outputCount(ControlLevel level, int rotors) {
  switch (level) {
    case ControlLevel::kAcceleration: return 3;    // a_des_W
    case ControlLevel::kAttitudeThrust: return 5;  // q_sp_WB (w, x, y, z), thrust_N
    case ControlLevel::kRatesThrust: return 4;     // rate_sp_B, thrust_N
    case ControlLevel::kThrustTorques: return 4;   // thrust_N, torque_B
    case ControlLevel::kRotorSpeeds: return rotors;  // omega_cmd, one per rotor
  }
  return 0;
}

/// The tick request's values, in protocol order (docs/external_controllers.md, "tick"): 31 + 2N
/// (the rotor speeds, then each rotor's known health).
constexpr int kTickFixedValues = 31;
constexpr int kTickMaxValues = kTickFixedValues + 2 * kMaxRotors;
int packTick(const ControllerInput& in, double dt, double* x) {
  int k = 0;
  x[k++] = in.t_s;
  x[k++] = dt;
  for (int i = 0; i < 3; ++i) x[k++] = in.p_W[i];
  for (int i = 0; i < 3; ++i) x[k++] = in.v_W[i];
  x[k++] = in.q_WB.w();
  x[k++] = in.q_WB.x();
  x[k++] = in.q_WB.y();
  x[k++] = in.q_WB.z();
  for (int i = 0; i < 3; ++i) x[k++] = in.omega_B[i];
  for (int i = 0; i < 3; ++i) x[k++] = in.p_ref_W[i];
  for (int i = 0; i < 3; ++i) x[k++] = in.v_ref_W[i];
  for (int i = 0; i < 3; ++i) x[k++] = in.a_ref_W[i];
  for (int i = 0; i < 3; ++i) x[k++] = in.j_ref_W[i];
  x[k++] = in.yaw_ref_rad;
  for (int i = 0; i < 3; ++i) x[k++] = in.specific_force_B[i];
  for (int i = 0; i < in.rotor_speeds_rad_s.size(); ++i) x[k++] = in.rotor_speeds_rad_s[i];
  for (int i = 0; i < in.rotor_speeds_rad_s.size(); ++i) x[k++] = i < in.rotor_health.size() ? in.rotor_health[i] : 1.0;
  return k;
}

/// The process groups of the controller processes alive, for endControllerProcesses (a signal
/// handler may read them: lock-free atomics only). A slot holds a group id or 0.
constexpr std::size_t kGroupSlots = 4096;
std::atomic<pid_t> g_groups[kGroupSlots];

void registerGroup(pid_t pgid) {
  for (auto& slot : g_groups) {
    pid_t empty = 0;
    if (slot.compare_exchange_strong(empty, pgid)) return;
  }
}
void unregisterGroup(pid_t pgid) {
  for (auto& slot : g_groups) {
    pid_t mine = pgid;
    if (slot.compare_exchange_strong(mine, 0)) return;
  }
}

/// Thrown inside this file only, caught by ProcessController (never leaves a Controller call).
struct ChannelError {
  std::string what;
};

/// One running controller process and its end of the channel.
class ControllerProcess {
 public:
  ControllerProcess(const ExternalControllerSpec& spec) : json_(spec.json_framing) {
    int sv[2];
    if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0) throw ChannelError{std::string("socketpair: ") + std::strerror(errno)};
    fd_ = sv[0];
    // The child's end above 3 so that dup2 to 3 really happens (and clears close-on-exec).
    const int child_end = fcntl(sv[1], F_DUPFD_CLOEXEC, 10);
    close(sv[1]);
    if (child_end < 0) throw ChannelError{std::string("fcntl: ") + std::strerror(errno)};
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, child_end, kChildFd);
    posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_adddup2(&fa, STDERR_FILENO, STDOUT_FILENO);
    posix_spawn_file_actions_addchdir_np(&fa, spec.working_dir.c_str());
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK);
    posix_spawnattr_setpgroup(&attr, 0);
    sigset_t all, none;
    sigfillset(&all);
    sigemptyset(&none);
    posix_spawnattr_setsigdefault(&attr, &all);
    posix_spawnattr_setsigmask(&attr, &none);
    std::vector<std::string> env_text{std::string("Y6SIM_CONTROLLER_FD=") + std::to_string(kChildFd),
                                      std::string("Y6SIM_FRAMING=") + (json_ ? "json" : "binary")};
    std::vector<char*> envp;
    for (char** e = environ; e && *e; ++e) {
      if (std::strncmp(*e, "Y6SIM_CONTROLLER_FD=", 20) != 0 && std::strncmp(*e, "Y6SIM_FRAMING=", 14) != 0) envp.push_back(*e);
    }
    for (auto& e : env_text) envp.push_back(e.data());
    envp.push_back(nullptr);
    std::vector<char*> argv;
    std::vector<std::string> args = spec.argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const int rc = posix_spawnp(&pid_, argv[0], &fa, &attr, argv.data(), envp.data());
    posix_spawn_file_actions_destroy(&fa);
    posix_spawnattr_destroy(&attr);
    close(child_end);
    if (rc != 0) {
      pid_ = -1;
      close(fd_);
      fd_ = -1;
      throw ChannelError{"cannot start '" + spec.argv[0] + "' in " + spec.working_dir + ": " + std::strerror(rc)};
    }
    registerGroup(pid_);  // its group id is its pid (POSIX_SPAWN_SETPGROUP with 0)
  }
  ~ControllerProcess() { stop(); }
  ControllerProcess(const ControllerProcess&) = delete;
  ControllerProcess& operator=(const ControllerProcess&) = delete;

  bool json() const { return json_; }

  /// Sends one message (binary: kind + body; json: the line).
  void send(char kind, const void* body, std::size_t n) {
    std::string buf;
    if (json_) {
      buf.assign(static_cast<const char*>(body), n);
      buf += '\n';
    } else {
      const auto len = static_cast<std::uint32_t>(n + 1);
      buf.resize(4 + n + 1);
      std::memcpy(buf.data(), &len, 4);
      buf[4] = kind;
      std::memcpy(buf.data() + 5, body, n);
    }
    std::size_t done = 0;
    while (done < buf.size()) {
      const ssize_t w = ::send(fd_, buf.data() + done, buf.size() - done, MSG_NOSIGNAL);
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) throw ChannelError{std::string("cannot write to the process (") + std::strerror(errno) + ")" + exitNote()};
      done += static_cast<std::size_t>(w);
    }
  }

  /// Receives one message within `timeout_s`: binary: kind and body; json: the line (kind 'L').
  std::pair<char, std::string> receive(double timeout_s) {
    const auto deadline = std::chrono::steady_clock::now() +
                          std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(timeout_s));
    if (json_) {
      while (true) {
        const std::size_t nl = pending_.find('\n');
        if (nl != std::string::npos) {
          std::string line = pending_.substr(0, nl);
          pending_.erase(0, nl + 1);
          return {'L', line};
        }
        if (pending_.size() > kMaxMessageBytes) throw ChannelError{"reply line longer than 1 MiB"};
        fill(deadline, timeout_s);
      }
    }
    while (pending_.size() < 4) fill(deadline, timeout_s);
    std::uint32_t len = 0;
    std::memcpy(&len, pending_.data(), 4);
    if (len == 0 || len > kMaxMessageBytes) throw ChannelError{"malformed frame (length " + std::to_string(len) + ")"};
    while (pending_.size() < 4 + len) fill(deadline, timeout_s);
    std::pair<char, std::string> m{pending_[4], pending_.substr(5, len - 1)};
    pending_.erase(0, 4 + len);
    return m;
  }

  /// Closes the channel (the process sees end of file and should exit), waits briefly, then
  /// kills its whole process group (what it forked too, even when it exited cleanly) and reaps
  /// it: no process and no zombie is left. The group is killed before the leader is reaped, so
  /// that its id cannot have been reused by then.
  void stop() {
    if (fd_ >= 0) close(fd_);
    fd_ = -1;
    if (pid_ <= 0) return;
    for (int i = 0; i < 50; ++i) {  // up to 0.5 s for a clean exit
      siginfo_t info{};
      if (waitid(P_PID, static_cast<id_t>(pid_), &info, WEXITED | WNOHANG | WNOWAIT) == 0 && info.si_pid == pid_) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    reap();
  }

  /// Kills at once (a process that failed: nothing it says is trusted any more).
  void killNow() {
    if (fd_ >= 0) close(fd_);
    fd_ = -1;
    if (pid_ > 0) reap();
  }

  /// A reply received beyond the one expected (a process that answers twice), or bytes of it
  /// already waiting in the channel: every later reply would answer the tick before.
  bool leftover() {
    if (!pending_.empty()) return true;
    pollfd p{fd_, POLLIN, 0};
    return fd_ >= 0 && poll(&p, 1, 0) > 0 && (p.revents & POLLIN);
  }

 private:
  /// SIGKILL to the group (the leader is not reaped yet: the id is still ours), then the reap.
  void reap() {
    kill(-pid_, SIGKILL);
    kill(pid_, SIGKILL);
    while (waitpid(pid_, nullptr, 0) < 0 && errno == EINTR) {
    }
    unregisterGroup(pid_);
    pid_ = -1;
  }

 public:

 private:
  void fill(std::chrono::steady_clock::time_point deadline, double timeout_s) {
    while (true) {
      const auto left = std::chrono::duration<double, std::milli>(deadline - std::chrono::steady_clock::now()).count();
      if (left <= 0.0) throw ChannelError{"no reply within " + numberText(timeout_s) + " s (timeout_s, init_timeout_s)"};
      pollfd p{fd_, POLLIN, 0};
      const int rc = poll(&p, 1, static_cast<int>(std::ceil(left)));
      if (rc < 0 && errno == EINTR) continue;
      if (rc < 0) throw ChannelError{std::string("poll: ") + std::strerror(errno)};
      if (rc == 0) continue;
      char buf[65536];
      const ssize_t n = recv(fd_, buf, sizeof(buf), 0);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) throw ChannelError{"the process closed the channel" + exitNote()};
      pending_.append(buf, static_cast<std::size_t>(n));
      return;
    }
  }

  /// ": it exited with status N" / ": killed by signal S" when the process has ended (then its
  /// group is killed, what it forked included, and it is reaped).
  std::string exitNote() {
    if (pid_ <= 0) return "";
    bool ended = false;
    for (int i = 0; i < 20 && !ended; ++i) {  // it may take a moment to be reapable
      siginfo_t info{};
      ended = waitid(P_PID, static_cast<id_t>(pid_), &info, WEXITED | WNOHANG | WNOWAIT) == 0 && info.si_pid == pid_;
      if (!ended) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (!ended) return "";
    kill(-pid_, SIGKILL);  // the group may outlive its leader
    int status = 0;
    const pid_t r = waitpid(pid_, &status, 0);
    unregisterGroup(pid_);
    pid_ = -1;
    if (r <= 0) return "";
    if (WIFEXITED(status)) return ": it exited with status " + std::to_string(WEXITSTATUS(status));
    if (WIFSIGNALED(status)) return std::string(": it was killed by signal ") + strsignal(WTERMSIG(status));
    return "";
  }

  bool json_;
  int fd_ = -1;
  pid_t pid_ = -1;
  std::string pending_;  ///< received bytes not consumed yet
};

/// Every controller process alive, over every controller block and sweep point: the idle ones
/// in the order they were given back (least recently used first) and a count of those alive (idle
/// or flying a run), kept at most the limit by ending idle ones before a new one starts. A run
/// holds one process, so with the limit at the batch's worker count no more processes live
/// than runs fly at once.
class ProcessRegistry {
 public:
  static ProcessRegistry& get() {
    static ProcessRegistry r;
    return r;
  }
  /// An idle process of `pool`, or a new one (after ending idle ones of any pool over the limit).
  std::unique_ptr<ControllerProcess> acquire(const void* pool, const ExternalControllerSpec& spec) {
    std::vector<std::unique_ptr<ControllerProcess>> ended;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      for (auto it = idle_.end(); it != idle_.begin();) {
        --it;
        if (it->first != pool) continue;
        auto p = std::move(it->second);
        idle_.erase(it);
        return p;
      }
      while (alive_ >= limit_ && !idle_.empty()) {
        ended.push_back(std::move(idle_.front().second));
        idle_.pop_front();
        --alive_;
      }
      ++alive_;
    }
    ended.clear();  // stopped outside the lock (each may take up to 0.5 s)
    try {
      return std::make_unique<ControllerProcess>(spec);
    } catch (...) {
      discarded();
      throw;
    }
  }
  void release(const void* pool, std::unique_ptr<ControllerProcess> p) {
    const std::lock_guard<std::mutex> lock(mutex_);
    idle_.emplace_back(pool, std::move(p));
  }
  /// A process of a run ended (killed after a failure).
  void discarded() {
    const std::lock_guard<std::mutex> lock(mutex_);
    --alive_;
  }
  /// Ends the idle processes of `pool` (its scenario is released).
  void drop(const void* pool) {
    std::vector<std::unique_ptr<ControllerProcess>> ended;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      for (auto it = idle_.begin(); it != idle_.end();) {
        if (it->first != pool) {
          ++it;
          continue;
        }
        ended.push_back(std::move(it->second));
        it = idle_.erase(it);
        --alive_;
      }
    }
  }
  void setLimit(std::size_t n) {
    const std::lock_guard<std::mutex> lock(mutex_);
    limit_ = n > 0 ? n : defaultLimit();
  }

 private:
  static std::size_t defaultLimit() { return std::max(1u, std::thread::hardware_concurrency()); }
  std::mutex mutex_;
  std::list<std::pair<const void*, std::unique_ptr<ControllerProcess>>> idle_;
  std::size_t alive_ = 0;
  std::size_t limit_ = defaultLimit();
};

/// The processes of one controller block (one loaded scenario): a run takes an idle one or
/// starts one, and gives it back after a clean run.
class ProcessPool {
 public:
  explicit ProcessPool(ExternalControllerSpec spec) : spec_(std::move(spec)) {}
  ~ProcessPool() { ProcessRegistry::get().drop(this); }
  ProcessPool(const ProcessPool&) = delete;
  ProcessPool& operator=(const ProcessPool&) = delete;
  std::unique_ptr<ControllerProcess> acquire() { return ProcessRegistry::get().acquire(this, spec_); }
  void release(std::unique_ptr<ControllerProcess> p) { ProcessRegistry::get().release(this, std::move(p)); }
  void discard(std::unique_ptr<ControllerProcess> p) {
    p->killNow();
    p.reset();
    ProcessRegistry::get().discarded();
  }
  const ExternalControllerSpec& spec() const { return spec_; }

 private:
  ExternalControllerSpec spec_;
};

nlohmann::json contextJson(const ControllerContext& ctx) {
  auto v3 = [](const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); };
  nlohmann::json rotors = nlohmann::json::array();
  const RotorGeometry& g = ctx.geometry;
  for (int r = 0; r < g.count; ++r) {
    rotors.push_back({{"position_m", v3(g.position_B.col(r))},
                      {"axis", v3(g.axis_B.col(r))},
                      {"spin", g.spin[r]},
                      {"efficiency", g.efficiency[r]},
                      {"k_f", g.k_f[r]},
                      {"k_tau", g.k_f[r] * g.torque_per_thrust_m[r]},
                      {"omega_min_rad_s", g.omega_min_rad_s[r]},
                      {"omega_max_rad_s", g.omega_max_rad_s[r]}});
  }
  return {{"mass_kg", ctx.mass_kg},
          {"gravity_m_s2", ctx.gravity_m_s2},
          {"inertia_kg_m2", v3(ctx.inertia_kg_m2)},
          {"thrust_min_N", ctx.thrust_min_N},
          {"thrust_max_N", ctx.thrust_max_N},
          {"torque_max_N_m", v3(ctx.torque_max_N_m)},
          {"inner_hz", ctx.inner_hz},
          {"position_hz", ctx.position_hz},
          {"rotor_count", g.count},
          {"rotors", rotors}};
}

/// One run flown by a pooled process.
class ProcessController final : public Controller {
 public:
  ProcessController(std::shared_ptr<ProcessPool> pool, const ControllerContext& ctx)
      : pool_(std::move(pool)), spec_(pool_->spec()), n_out_(outputCount(spec_.level, ctx.rotor_count)) {
    limits_.tilt_max_rad = spec_.tilt_max_deg * kDegToRad;
    try {
      proc_ = pool_->acquire();
      nlohmann::json init = {{"type", "init"},
                             {"protocol", kExternalProtocolVersion},
                             {"controller", spec_.name},
                             {"scenario", ctx.scenario},
                             {"seed", ctx.seed},
                             {"level", toString(spec_.level)},
                             {"rate", toString(spec_.rate)},
                             {"config", nlohmann::json::parse(spec_.config_json)},
                             {"vehicle", contextJson(ctx)}};
      const std::string text = init.dump();
      if (proc_->leftover()) throw ChannelError{"bytes were waiting in the channel before the init (a reply of an earlier run?)"};
      proc_->send('J', text.data(), text.size());
      const auto [kind, body] = proc_->receive(spec_.init_timeout_s);
      if (kind == 'E') throw ChannelError{"refused: " + body};
      if (kind != 'J' && kind != 'L') throw ChannelError{"init: expected a JSON reply"};
      const nlohmann::json ready = nlohmann::json::parse(body, nullptr, false);
      if (ready.is_discarded() || !ready.is_object()) throw ChannelError{"init: the reply is not a JSON object"};
      if (ready.value("type", "") == "error") throw ChannelError{"refused: " + ready.value("message", "")};
      if (ready.value("type", "") != "ready") throw ChannelError{"init: expected {\"type\": \"ready\", ...}"};
      if (!ready.contains("protocol") || ready["protocol"] != kExternalProtocolVersion) {
        throw ChannelError{"init: the process speaks protocol " + (ready.contains("protocol") ? ready["protocol"].dump() : "?") +
                           ", y6sim " + std::to_string(kExternalProtocolVersion)};
      }
      if (ready.contains("internals")) {
        if (!ready["internals"].is_array()) throw ChannelError{"init: internals must be a list of names"};
        if (ready["internals"].size() > kMaxExternalInternals) {
          throw ChannelError{"internals: at most " + std::to_string(kMaxExternalInternals) +
                             " internal signals, got " + std::to_string(ready["internals"].size())};
        }
        for (const auto& n : ready["internals"]) {
          if (!n.is_string()) throw ChannelError{"init: internals must be a list of names"};
          names_.push_back(n.get<std::string>());
        }
        if (const std::string problem = internalNamesProblem(names_); !problem.empty()) {
          names_.clear();
          throw ChannelError{"internals: " + problem};
        }
      }
      values_.assign(names_.size(), std::nan(""));
    } catch (const ChannelError& e) {
      fail("init: " + e.what, 0.0);
    } catch (const std::exception& e) {
      fail(std::string("init: ") + e.what(), 0.0);
    }
  }
  ~ProcessController() override {
    if (!proc_) return;
    // A process that failed, or that left a reply unread (it answered the last tick twice), is
    // not trusted with another run.
    if (failure_.empty() && !proc_->leftover()) {
      pool_->release(std::move(proc_));
    } else {
      pool_->discard(std::move(proc_));
    }
  }

  ControllerOutput update(const ControllerInput& in, double dt) override {
    if (failure_.empty()) {
      try {
        exchange(in, dt);
      } catch (const ChannelError& e) {
        fail(e.what, in.t_s);
      } catch (const std::exception& e) {
        fail(e.what(), in.t_s);
      }
    }
    return out_;
  }
  AttitudeMappingLimits mappingLimits() const override { return limits_; }
  std::vector<std::string> internalNames() const override { return names_; }
  void internals(std::vector<double>& out) const override { out = values_; }
  const std::string* failure() const override { return failure_.empty() ? nullptr : &failure_; }

 private:
  void exchange(const ControllerInput& in, double dt) {
    double x[kTickMaxValues];
    const int n_x = packTick(in, dt, x);
    const std::size_t n_reply = static_cast<std::size_t>(n_out_) + names_.size();
    reply_.assign(n_reply, 0.0);
    // Lockstep: one reply per message. A reply already waiting answers nothing that was asked
    // (the process answered the last tick or the init twice): read as this tick's reply it
    // would shift every later answer by one tick.
    if (proc_->leftover()) {
      throw ChannelError{"protocol error: a reply was waiting before the tick was sent (the process answered an "
                         "earlier message twice)"};
    }
    if (proc_->json()) {
      const std::string line = nlohmann::json{{"type", "tick"}, {"x", std::vector<double>(x, x + n_x)}}.dump();
      proc_->send('L', line.data(), line.size());
      const auto [kind, body] = proc_->receive(spec_.timeout_s);
      const nlohmann::json j = nlohmann::json::parse(body, nullptr, false);
      if (j.is_discarded() || !j.is_object()) throw ChannelError{"garbled reply (not a JSON object): " + body.substr(0, 80)};
      if (j.value("type", "") == "error") throw ChannelError{"the process reported: " + j.value("message", "")};
      if (!j.contains("u") || !j["u"].is_array() || j["u"].size() != n_reply) {
        throw ChannelError{"garbled reply: expected \"u\" with " + std::to_string(n_reply) + " numbers"};
      }
      for (std::size_t i = 0; i < n_reply; ++i) {
        if (!j["u"][i].is_number()) throw ChannelError{"garbled reply: u[" + std::to_string(i) + "] is not a number"};
        reply_[i] = j["u"][i].get<double>();
      }
    } else {
      proc_->send('T', x, static_cast<std::size_t>(n_x) * sizeof(double));
      const auto [kind, body] = proc_->receive(spec_.timeout_s);
      if (kind == 'E') throw ChannelError{"the process reported: " + body};
      if (kind == 'J') {
        throw ChannelError{"protocol error: a JSON message where the tick's reply was expected (the process answered "
                           "its init twice?)"};
      }
      if (kind != 'U' || body.size() != n_reply * sizeof(double)) {
        throw ChannelError{"garbled reply: expected kind 'U' with " + std::to_string(n_reply) + " float64, got kind " +
                           std::to_string(static_cast<int>(static_cast<unsigned char>(kind))) + " with " +
                           std::to_string(body.size()) + " bytes"};
      }
      std::memcpy(reply_.data(), body.data(), body.size());
    }
    for (int i = 0; i < n_out_; ++i) {
      if (!std::isfinite(reply_[i])) throw ChannelError{"the reply's output " + std::to_string(i) + " is not finite"};
    }
    const double* u = reply_.data();
    switch (spec_.level) {
      case ControlLevel::kAcceleration: out_.a_des_W = Eigen::Vector3d(u[0], u[1], u[2]); break;
      case ControlLevel::kAttitudeThrust:
        out_.q_sp_WB = Eigen::Quaterniond(u[0], u[1], u[2], u[3]);
        out_.thrust_N = u[4];
        break;
      case ControlLevel::kRatesThrust:
        out_.rate_sp_B = Eigen::Vector3d(u[0], u[1], u[2]);
        out_.thrust_N = u[3];
        break;
      case ControlLevel::kThrustTorques:
        out_.thrust_N = u[0];
        out_.torque_B = Eigen::Vector3d(u[1], u[2], u[3]);
        break;
      case ControlLevel::kRotorSpeeds:
        out_.omega_cmd_rad_s.resize(n_out_);
        for (int r = 0; r < n_out_; ++r) out_.omega_cmd_rad_s[r] = u[r];
        break;
    }
    for (std::size_t i = 0; i < names_.size(); ++i) values_[i] = reply_[static_cast<std::size_t>(n_out_) + i];
  }

  void fail(const std::string& what, double t_s) {
    failure_ = "process controller '" + spec_.name + "': " + what + " at t = " + numberText(t_s) + " s";
  }

  std::shared_ptr<ProcessPool> pool_;
  const ExternalControllerSpec& spec_;
  const int n_out_;
  AttitudeMappingLimits limits_;
  std::unique_ptr<ControllerProcess> proc_;
  ControllerOutput out_;
  std::vector<double> reply_;
  std::vector<std::string> names_;
  std::vector<double> values_;
  std::string failure_;
};

}  // namespace

void endControllerProcesses() {
  for (auto& slot : g_groups) {
    const pid_t pgid = slot.load();
    if (pgid > 0) kill(-pgid, SIGKILL);
  }
}

void setControllerProcessLimit(std::size_t n) { ProcessRegistry::get().setLimit(n); }

ControllerFactory makeProcessFactory(const ExternalControllerSpec& spec) {
  auto pool = std::make_shared<ProcessPool>(spec);
  return [pool](const ControllerContext& ctx) { return std::make_unique<ProcessController>(pool, ctx); };
}

}  // namespace y6sim
