// Hardening, third round (issue 27): sweeps that lie, process controllers that leave nothing
// behind, plugins resolved next to their fragment and kept off stdout, and the second pass's
// leftovers. Each test is a case of its own, not the example.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include "test_helpers.hpp"

namespace y6sim {
namespace {

namespace fs = std::filesystem;

using test::readFile;

fs::path workDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("y6sim_hardening3_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void writeText(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

struct Cli {
  int exit_code = -1;
  std::string out;  ///< stdout
  std::string err;  ///< stderr
};

/// y6sim with `args`, in folder `dir` (through `sh -c`; `args` must not hold a single quote).
Cli y6sim(const std::string& args, const fs::path& dir) {
  const std::string cmd = "sh -c 'cd " + dir.string() + " && " + std::string(Y6SIM_BINARY) + " " + args + " > " +
                          (dir / "stdout.txt").string() + " 2> " + (dir / "stderr.txt").string() + "'";
  const int status = std::system(cmd.c_str());
  Cli r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = readFile(dir / "stdout.txt");
  r.err = readFile(dir / "stderr.txt");
  return r;
}

const std::string kBase = test::sourcePath("tests/data/scenarios/ok_base.yaml");
const std::string kPythonClient = test::sourcePath("examples/python_pd");

/// A Python process controller at `path`: a PD on position; `body` runs at each tick with the
/// reply `a` computed (it may send it, twice, or hang), `on_init` at each init.
void writeController(const fs::path& path, const std::string& on_init, const std::string& body,
                     const std::string& internals = "[]") {
  writeText(path, "import os, sys, time\nsys.path.insert(0, '" + kPythonClient +
                      "')\nimport y6sim_controller as y\nch = y._Channel()\nticks = 0\nwhile True:\n"
                      "    try:\n        kind, m = ch.receive()\n    except EOFError:\n        break\n"
                      "    if kind == 'init':\n" +
                      on_init +
                      "        ch.send_json({'type': 'ready', 'protocol': y.PROTOCOL, 'internals': " + internals +
                      "})\n        continue\n    x = y.Tick(m)\n    ticks += 1\n"
                      "    a = [2.0 * (x.p_ref_W[i] - x.p_W[i]) + 2.2 * (x.v_ref_W[i] - x.v_W[i]) for i in range(3)]\n" +
                      body);
}

/// A fragment defining the process controller `mine` that runs `script`.
void writeProcessFragment(const fs::path& path, const fs::path& script, const std::string& extra = "") {
  writeText(path, "mine:\n  process: [/usr/bin/python3, " + script.string() + "]\n  level: acceleration\n" + extra);
}

/// The status of the single run JSON under `dir/runs`.
std::string runStatus(const fs::path& dir) {
  for (const auto& e : fs::recursive_directory_iterator(dir / "runs")) {
    if (e.path().extension() != ".json") continue;
    const std::string text = readFile(e.path());
    const std::size_t at = text.find("\"status\": \"");
    if (at != std::string::npos) return text.substr(at + 11, text.find('"', at + 11) - at - 11);
  }
  return "";
}

// ---- Sweeps that lie -------------------------------------------------------------------------

TEST(Hardening3Sweeps, AKeySweptInsideAnotherSweptKeyIsRefusedNamingBoth) {
  const fs::path dir = workDir("nested");
  const std::string element = "--set \"trajectory.elements[1]={kind: line, to_m: [4, 0, 5], speed_m_s: 1}\"";
  for (const std::string& args : {"--set trajectory.elements[1].speed_m_s=2,3 " + element,
                                  element + " --set trajectory.elements[1].speed_m_s=2,3"}) {
    const Cli r = y6sim("sweep " + kBase + " " + args + " --out o --list-runs", dir);
    EXPECT_EQ(r.exit_code, 1) << args;
    EXPECT_NE(r.err.find("--set trajectory.elements[1].speed_m_s: the key lies inside --set trajectory.elements[1],"),
              std::string::npos)
        << r.err;
    EXPECT_TRUE(r.out.empty());
  }
}

TEST(Hardening3Sweeps, RangeBoundsArePlainDecimalsWithAFiniteWidthAndRoomForEveryPoint) {
  const fs::path dir = workDir("range");
  for (const char* bounds : {"0x2:0x3", "2 :3", "2: 3", "2:3 ", " 2:3", "+inf:3", "2:3e", "1e999:2"}) {
    const Cli r = y6sim("sweep " + kBase + " --lhs 3 --range \"vehicle.mass_kg=" + bounds + "\" --out o --list-runs", dir);
    EXPECT_EQ(r.exit_code, 1) << bounds;
    EXPECT_NE(r.err.find("--range vehicle.mass_kg: expected LO:HI with finite decimal numbers"), std::string::npos)
        << bounds << ": " << r.err;
  }
  Cli r = y6sim("sweep " + kBase + " --lhs 3 --range wind.direction_from_deg=-1.5e308:1.6e308 --out o --list-runs", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("the width HI - LO must be a finite number"), std::string::npos) << r.err;
  r = y6sim("sweep " + kBase + " --lhs 6 --range wind.speed_m_s=3:3.0000000000000009 --out o --list-runs", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("is too narrow for 6 distinct values"), std::string::npos) << r.err;
}

TEST(Hardening3Sweeps, ErrorsNameTheOptionThatWasTyped) {
  const fs::path dir = workDir("options");
  // A point of a Latin hypercube out of its key's range: the --range is blamed, not a --set.
  Cli r = y6sim("sweep " + kBase + " --lhs 2 --range gps.rate_hz=-9:-8 --out o --list-runs", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err.rfind("error: --range gps.rate_hz=-", 0), 0u) << r.err;
  EXPECT_EQ(r.err.find("--set"), std::string::npos) << r.err;
  // A bad fixed value and a malformed fixed override: the --fix is blamed.
  r = y6sim("sweep " + kBase + " --set wind.speed_m_s=1,2 --fix gps.preset=sideways --out o --list-runs", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err.rfind("error: --fix gps.preset=sideways: ", 0), 0u) << r.err;
  r = y6sim("sweep " + kBase + " --set wind.speed_m_s=1,2 --fix gps --out o --list-runs", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "error: --fix: expected KEY=VALUE (a dotted key path), got 'gps'\n");
  r = y6sim("compare " + kBase + " --controllers pid_pos --seeds 1-2 --mcap --mcap-seeds 2,2 --out o", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("error: --mcap-seeds: seed 2 is listed twice"), std::string::npos) << r.err;
}

TEST(Hardening3Sweeps, AnOversizedDesignIsRefusedBeforeAnyPointIsLoaded) {
  const fs::path dir = workDir("oversized");
  Cli r = y6sim("sweep " + kBase + " --lhs 10001 --range wind.speed_m_s=0:1 --out o --list-runs", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--lhs: expected a number of points from 1 to 10000"), std::string::npos) << r.err;
  std::string values;
  for (int i = 0; i < 101; ++i) values += (i ? "," : "") + std::to_string(i);
  r = y6sim("sweep " + kBase + " --set wind.speed_m_s=" + values + " --set wind.direction_from_deg=" + values +
                " --out o --list-runs",
            dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("the grid has more than 10000 points"), std::string::npos) << r.err;
  // 9000 points x 2 controllers x 20 seeds: counted from the base scenario, before the points.
  r = y6sim("sweep " + kBase + " --lhs 9000 --range wind.speed_m_s=0:1 --seeds 1-20 --out o --list-runs", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("runs, got 9000 points x 2 controllers x 20 seeds"), std::string::npos) << r.err;
}

TEST(Hardening3Sweeps, ASweptDistributionAndASweptSeedGiveColumnsOfDistinctNames) {
  const fs::path dir = workDir("columns");
  const Cli r = y6sim("sweep " + kBase +
                          " --controllers pid_pos --jobs 2 --set \"vehicle.mass_kg={normal: [2.4, 0.01], truncate: [2.3, 2.5]}\" --set seed=5,6"
                          " --out o",
                      dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = readFile(dir / "o" / "sweep_base.csv");
  const std::string header = csv.substr(0, csv.find('\n'));
  std::set<std::string> names;
  std::stringstream ss(header);
  for (std::string name; std::getline(ss, name, ',');) EXPECT_TRUE(names.insert(name).second) << name << " in " << header;
  EXPECT_TRUE(names.count("vehicle.mass_kg")) << header;
  EXPECT_TRUE(names.count("drawn:vehicle.mass_kg")) << header;
  EXPECT_TRUE(names.count("swept:seed")) << header;
}

TEST(Hardening3Sweeps, ADistributionInAnExternalControllersBlockIsRefusedAtItsLine) {
  const fs::path dir = workDir("external_draw");
  writeController(dir / "pd.py", "", "    ch.send_values(a)\n");
  for (const auto& [extra, at] : {std::pair<std::string, std::string>{"  tilt_max_deg: {uniform: [30, 40]}\n", "frag.yaml:4:17: mine.tilt_max_deg: "},
                                  {"  config:\n    gains: [1, {scale_normal: 0.1}]\n", "frag.yaml:5:16: mine.config.gains[1]: "}}) {
    writeProcessFragment(dir / "frag.yaml", dir / "pd.py", extra);
    const Cli r = y6sim("validate " + kBase + " --include frag.yaml", dir);
    EXPECT_EQ(r.exit_code, 1) << extra;
    EXPECT_NE(r.err.find(at), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("a distribution here would be recorded but not flown"), std::string::npos) << r.err;
  }
}


// ---- Process controllers ---------------------------------------------------------------------

TEST(Hardening3Process, AReplyLeftInTheChannelIsAProtocolErrorNotAShiftedRun) {
  const fs::path dir = workDir("twice");
  // One process answers its init twice, the other its fourth tick.
  for (const auto& [on_init, body] :
       {std::pair<std::string, std::string>{"        ch.send_json({'type': 'ready', 'protocol': y.PROTOCOL, 'internals': []})\n",
                                            "    ch.send_values(a)\n"},
        {"", "    ch.send_values(a)\n    if ticks == 4:\n        ch.send_values(a)\n"}}) {
    writeController(dir / "twice.py", on_init, body);
    writeProcessFragment(dir / "frag.yaml", dir / "twice.py");
    fs::remove_all(dir / "o");
    const Cli r = y6sim("compare " + kBase + " --include frag.yaml --controllers mine --seeds 1 --out o", dir);
    EXPECT_EQ(runStatus(dir / "o"), "controller_error") << r.err;
    const std::string json = readFile(fs::path(dir / "o" / "runs" / "base" / "mine_seed1.json"));
    // Caught before the next tick is sent (or, when the extra reply comes late, at the one after).
    EXPECT_NE(json.find("protocol error: a"), std::string::npos) << json;
  }
}

/// The processes of group `pgid` that are alive (not zombies), from /proc.
int liveProcessesOfGroup(pid_t pgid) {
  int n = 0;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string stat = readFile(e.path() / "stat");
    const std::size_t close = stat.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(stat.substr(close + 2));
    char state = 0;
    long ppid = 0, pgrp = 0;
    rest >> state >> ppid >> pgrp;
    if (pgrp == pgid && state != 'Z' && state != 'X') ++n;
  }
  return n;
}

/// Starts y6sim with `args` in `dir` (stdout and stderr to files), returns its pid.
pid_t startY6sim(const std::vector<std::string>& args, const fs::path& dir) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (chdir(dir.c_str()) != 0) _exit(127);
    const std::string out = (dir / "stdout.txt").string(), err = (dir / "stderr.txt").string();
    if (!freopen(out.c_str(), "w", stdout) || !freopen(err.c_str(), "w", stderr)) _exit(127);
    std::vector<char*> argv{const_cast<char*>(Y6SIM_BINARY)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(Y6SIM_BINARY, argv.data());
    _exit(127);
  }
  return pid;
}

/// Waits up to `seconds` for `pid` to end; SIGKILL and false when it does not.
bool waitEnd(pid_t pid, double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  return false;
}

/// A controller that forks a sleeping child at its init, writes its group id to `pgid`, then
/// hangs at its first tick (its timeout is an hour: only a signal ends the run).
void writeForkAndHang(const fs::path& dir) {
  writeController(dir / "hang.py",
                  "        if os.fork() == 0:\n            time.sleep(3600)\n            os._exit(0)\n"
                  "        open('pgid.tmp', 'w').write(str(os.getpgid(0)))\n        os.rename('pgid.tmp', 'pgid')\n",
                  "    time.sleep(3600)\n");
  writeProcessFragment(dir / "frag.yaml", dir / "hang.py", "  timeout_s: 3600\n  init_timeout_s: 3600\n");
}

/// The group id the controller wrote (0 when it did not within 30 s).
pid_t waitForGroup(const fs::path& dir) {
  for (int i = 0; i < 1500 && !fs::exists(dir / "pgid"); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  return fs::exists(dir / "pgid") ? static_cast<pid_t>(std::stol(readFile(dir / "pgid"))) : 0;
}

TEST(Hardening3Process, TwoInterruptsOfABatchLeaveNoProcessOfAControllersGroup) {
  const fs::path dir = workDir("sigint_compare");
  writeForkAndHang(dir);
  const pid_t y = startY6sim({"compare", kBase, "--include", "frag.yaml", "--controllers", "mine", "--seeds", "1-2",
                              "--jobs", "1", "--out", "o"},
                             dir);
  const pid_t pgid = waitForGroup(dir);
  ASSERT_GT(pgid, 0) << readFile(dir / "stderr.txt");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the first tick is sent: it hangs
  EXPECT_EQ(liveProcessesOfGroup(pgid), 2);                    // the controller and its child
  kill(y, SIGINT);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  kill(y, SIGINT);
  ASSERT_TRUE(waitEnd(y, 20.0)) << "y6sim did not end after two SIGINTs";
  for (int i = 0; i < 100 && liveProcessesOfGroup(pgid) > 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(liveProcessesOfGroup(pgid), 0) << "a process of the controller's group outlived y6sim";
}

TEST(Hardening3Process, OneInterruptOfRunLeavesNoProcessOfAControllersGroup) {
  const fs::path dir = workDir("sigint_run");
  writeForkAndHang(dir);
  const pid_t y = startY6sim({"run", kBase, "--include", "frag.yaml", "--controller", "mine", "--out", "o"}, dir);
  const pid_t pgid = waitForGroup(dir);
  ASSERT_GT(pgid, 0) << readFile(dir / "stderr.txt");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  kill(y, SIGINT);
  ASSERT_TRUE(waitEnd(y, 20.0)) << "y6sim run did not end after a SIGINT";
  for (int i = 0; i < 100 && liveProcessesOfGroup(pgid) > 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(liveProcessesOfGroup(pgid), 0) << "a process of the controller's group outlived y6sim run";
}

TEST(Hardening3Process, AChildForkedByAControllerThatExitsCleanlyIsEnded) {
  const fs::path dir = workDir("grandchild");
  // The controller forks a sleeper at its init and flies normally; y6sim closes the channel at
  // the end and the controller exits: its child must not outlive the batch.
  writeController(dir / "forks.py",
                  "        if os.fork() == 0:\n            time.sleep(3600)\n            os._exit(0)\n"
                  "        open('pgid', 'w').write(str(os.getpgid(0)))\n",
                  "    ch.send_values(a)\n");
  writeProcessFragment(dir / "frag.yaml", dir / "forks.py");
  const Cli r = y6sim("compare " + kBase + " --include frag.yaml --controllers mine --seeds 1 --out o --set duration_s=0.5", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const pid_t pgid = static_cast<pid_t>(std::stol(readFile(dir / "pgid")));
  for (int i = 0; i < 100 && liveProcessesOfGroup(pgid) > 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(liveProcessesOfGroup(pgid), 0);
}

TEST(Hardening3Process, ASweepKeepsAtMostJobsControllerProcessesAlive) {
  const fs::path dir = workDir("pool");
  // Each init appends its pid to `pids` and counts the earlier ones still alive.
  writeController(dir / "count.py",
                  "        alive = 0\n"
                  "        for p in (open('pids').read().split() if os.path.exists('pids') else []):\n"
                  "            try:\n                os.kill(int(p), 0)\n"
                  "                alive += open('/proc/%s/stat' % p).read().rsplit(')', 1)[1].split()[0] != 'Z'\n"
                  "            except (OSError, IndexError):\n                pass\n"
                  "        open('alive', 'a').write('%d\\n' % alive)\n"
                  "        open('pids', 'a').write('%d\\n' % os.getpid())\n",
                  "    ch.send_values(a)\n");
  writeProcessFragment(dir / "frag.yaml", dir / "count.py");
  const Cli r = y6sim("sweep " + kBase + " --include frag.yaml --controllers mine --seeds 1 --jobs 1 --fix duration_s=0.3"
                      " --set wind.speed_m_s=0,1,2,3 --out o",
                      dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string alive = readFile(dir / "alive");
  EXPECT_EQ(alive, "0\n0\n0\n0\n") << "processes alive when each point's process started";
}

TEST(Hardening3Process, ResumeFliesAgainWhenTheControllerProgramChanged) {
  const fs::path dir = workDir("resume_program");
  writeController(dir / "pd.py", "", "    ch.send_values(a)\n");
  writeProcessFragment(dir / "frag.yaml", dir / "pd.py");
  const std::string args = "compare " + kBase + " --include frag.yaml --controllers mine --seeds 1 --set duration_s=0.3 --out o";
  ASSERT_EQ(y6sim(args, dir).exit_code, 0);
  Cli r = y6sim(args + " --resume", dir);
  EXPECT_NE(r.err.find("resume: 1 of 1 runs already done"), std::string::npos) << r.err;
  std::ofstream(dir / "pd.py", std::ios::app) << "# changed\n";
  r = y6sim(args + " --resume", dir);
  EXPECT_EQ(r.err.find("already done"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("external controller's files changed"), std::string::npos) << r.err;
}

TEST(Hardening3Process, InternalSignalsNamedAsTimeSeriesColumnsAreAControllerError) {
  const fs::path dir = workDir("shadow");
  for (const std::string name : {"t", "est_p_z", "rotor_1"}) {
    writeController(dir / "shadow.py", "", "    ch.send_values(a + [1.0])\n", "['" + name + "']");
    writeProcessFragment(dir / "frag.yaml", dir / "shadow.py");
    fs::remove_all(dir / "o");
    const Cli r = y6sim("compare " + kBase + " --include frag.yaml --controllers mine --seeds 1 --set duration_s=0.3 --out o", dir);
    EXPECT_EQ(runStatus(dir / "o"), "controller_error") << name << ": " << r.err;
    EXPECT_NE(readFile(dir / "o" / "runs" / "base" / "mine_seed1.json").find("is named as a column of the time series"),
              std::string::npos)
        << name;
  }
}

TEST(Hardening3Process, AConfigTextThatIsNotUtf8IsRefusedAtItsLine) {
  const fs::path dir = workDir("utf8");
  writeController(dir / "pd.py", "", "    ch.send_values(a)\n");
  writeProcessFragment(dir / "frag.yaml", dir / "pd.py", "  config:\n    label: \"caf\xe9\"\n");
  Cli r = y6sim("validate " + kBase + " --include frag.yaml", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("frag.yaml:5:12: mine.config.label: expected UTF-8 text"), std::string::npos) << r.err;
  // The same text given on the command line (recorded in a batch's manifest, which is JSON).
  r = y6sim("compare " + kBase + " --controllers pid_pos --seeds 1 --set \"description=caf\xe9\" --out o", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err.find("json.exception"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--set description: expected UTF-8 text"), std::string::npos) << r.err;
}

// ---- Plugins ---------------------------------------------------------------------------------

/// A fragment `frag.yaml` in `dir` with the fault plugin block `mine` naming `plugin`.
void writePluginFragment(const fs::path& dir, const std::string& plugin, const std::string& fault) {
  writeText(dir / "frag.yaml", "mine:\n  plugin: " + plugin + "\n  level: acceleration\n  config: {fault: " + fault +
                                   ", after: 3}\n");
}

TEST(Hardening3Plugins, ARelativeOrBarePluginIsTheFileNextToTheFragment) {
  const fs::path dir = workDir("plugin_path");
  fs::create_directories(dir / "sub");
  // A dot-relative name with the fragment in the current folder, and a bare name that is also a
  // system library's (libm.so.6 has no y6sim entry point: loading it would fail).
  for (const auto& [folder, name] : {std::pair<fs::path, std::string>{dir, "./mine.so"}, {dir / "sub", "libm.so.6"}}) {
    const std::string file = name.substr(name.rfind('/') + 1);
    fs::copy_file(Y6SIM_TEST_FAULT_PLUGIN, folder / file, fs::copy_options::overwrite_existing);
    writePluginFragment(folder, name, "none");
    const fs::path frag = folder == dir ? fs::path("frag.yaml") : fs::path("sub/frag.yaml");
    const Cli r = y6sim("compare " + kBase + " --include " + frag.string() + " --controllers mine --seeds 1 --set duration_s=0.3 --out o", dir);
    EXPECT_EQ(r.exit_code, 0) << name << ": " << r.err;
    EXPECT_EQ(runStatus(dir / "o"), "completed") << name << ": " << r.err;
    fs::remove_all(dir / "o");
  }
  // A bare name with no such file next to the fragment is not looked up elsewhere.
  writePluginFragment(dir, "libc.so.6", "none");
  const Cli r = y6sim("validate " + kBase + " --include frag.yaml", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("mine.plugin: library not found"), std::string::npos) << r.err;
}

TEST(Hardening3Plugins, AFailingInternalsCallIsAControllerError) {
  const fs::path dir = workDir("plugin_internals");
  writePluginFragment(dir, Y6SIM_TEST_FAULT_PLUGIN, "internals");
  // internals is called at each row of the time series, which `run` writes.
  const Cli r = y6sim("run " + kBase + " --include frag.yaml --controller mine --out o", dir);
  const std::string json = readFile(dir / "o" / "base" / "mine_seed4.json");
  EXPECT_NE(json.find("\"status\": \"controller_error\""), std::string::npos) << r.err << json;
  EXPECT_NE(json.find("internals returned status 3: failed on purpose"), std::string::npos) << json;
}

TEST(Hardening3Plugins, APluginPrintingToStdoutDoesNotReachTheProgramsStdout) {
  const fs::path dir = workDir("plugin_stdout");
  writePluginFragment(dir, Y6SIM_TEST_FAULT_PLUGIN, "print");
  // --list-runs flies a probe of the first run: the plugin prints at its creation and updates.
  Cli r = y6sim("compare " + kBase + " --include frag.yaml --controllers mine,pid_pos --seeds 1-2 --out o --list-runs", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream lines(r.out);
  int n = 0;
  for (std::string line; std::getline(lines, line); ++n) {
    EXPECT_EQ(std::count(line.begin(), line.end(), '\t'), 5) << "not a run line: " << line;
  }
  EXPECT_EQ(n, 4);
  EXPECT_NE(r.err.find("fault_plugin: update"), std::string::npos) << "the plugin's prints go to stderr";
  // validate's report, with the library loaded (and its constructor run), is stdout alone.
  r = y6sim("validate " + kBase + " --include frag.yaml", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.find("fault_plugin"), std::string::npos) << r.out;
}

// ---- Second pass leftovers -------------------------------------------------------------------

/// ok_base with its trajectory replaced by `elements` (a sequence's list, indented 4).
std::string withElements(const std::string& elements) {
  return "include:\n  - " + kBase + "\ntrajectory:\n  kind: sequence\n  elements:\n" + elements;
}

TEST(Hardening3Leftovers, TwoElementsOfOneNameAreRefusedAtTheSecond) {
  const fs::path dir = workDir("dup_names");
  // Written twice; and written as the name another element gets made up (`line_2`).
  writeText(dir / "a.yaml", withElements("    - {kind: hover, name: up, point_m: [0, 0, 5], duration_s: 1}\n"
                                         "    - {kind: line, to_m: [3, 0, 5], speed_m_s: 1}\n"
                                         "    - {kind: line, name: up, to_m: [3, 3, 5], speed_m_s: 1}\n"));
  Cli r = y6sim("validate a.yaml", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("a.yaml:8:26: trajectory.elements[2].name: is also the name of element 0"), std::string::npos) << r.err;
  writeText(dir / "b.yaml", withElements("    - {kind: hover, name: line_2, point_m: [0, 0, 5], duration_s: 1}\n"
                                         "    - {kind: line, to_m: [3, 0, 5], speed_m_s: 1}\n"
                                         "    - {kind: line, to_m: [3, 3, 5], speed_m_s: 1}\n"));
  r = y6sim("validate b.yaml", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("b.yaml:6:27: trajectory.elements[0].name: is also the name of element 2"), std::string::npos) << r.err;
  writeText(dir / "c.yaml", withElements("    - {kind: hover, name: whole, point_m: [0, 0, 5], duration_s: 1}\n"));
  r = y6sim("validate c.yaml", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("c.yaml:6:27: trajectory.elements[0].name: is the name of a segment of every run"), std::string::npos)
      << r.err;
}

TEST(Hardening3Leftovers, FlightLevelChecksBlameTheElement) {
  const fs::path dir = workDir("flight_checks");
  writeText(dir / "low.yaml", withElements("    - {kind: hover, point_m: [0, 0, 5], duration_s: 1}\n"
                                           "    - {kind: line, to_m: [3, 0, 2], speed_m_s: 1}\n"
                                           "    - {kind: line, to_m: [6, 0, -1], speed_m_s: 1}\n"));
  Cli r = y6sim("validate low.yaml", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("low.yaml:8:7: trajectory.elements[2]: every reference point must be above the ground"),
            std::string::npos)
      << r.err;
  writeText(dir / "long.yaml", withElements("    - {kind: hover, point_m: [0, 0, 5], duration_s: 7000}\n"
                                            "    - {kind: hover, point_m: [0, 0, 5], duration_s: 300}\n"));
  r = y6sim("validate long.yaml", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("long.yaml:7:7: trajectory.elements[1]: the flight must last at most 7200 s"), std::string::npos)
      << r.err;
  writeText(dir / "far.yaml", withElements("    - {kind: hover, point_m: [0, 0, 5], duration_s: 1}\n"
                                           "    - {kind: line, to_m: [60000, 0, 5], speed_m_s: 25}\n"
                                           "    - {kind: line, to_m: [0, 0, 5], speed_m_s: 25}\n"));
  r = y6sim("validate far.yaml", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("far.yaml:8:7: trajectory.elements[2]: the reference path must be at most 100000 m long"),
            std::string::npos)
      << r.err;
}

TEST(Hardening3Leftovers, AnEstimatorHistoryTooShortForTheGpsLatencyHasALine) {
  const fs::path dir = workDir("history");
  writeText(dir / "late.yaml", "include:\n  - " + kBase + "\ngps:\n  preset: rtk\n  latency_s: 1.5\n");
  const Cli r = y6sim("validate late.yaml", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("late.yaml:5:14: gps.latency_s: with estimator.history_s at its default"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace y6sim
