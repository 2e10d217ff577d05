// Shared helpers of the test binary: paths into the source tree and the default vehicle.
#pragma once

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>
#include <string>

#include "y6sim/config/config.hpp"
#include "y6sim/control/loaders.hpp"
#include "y6sim/control/registry.hpp"
#include "y6sim/model/vehicle.hpp"
#include "y6sim/scenario/loaders.hpp"
#include "y6sim/scenario/scenario.hpp"

namespace y6sim::test {

/// The whole content of a file ("" when it cannot be read).
inline std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A manifest without its `invocation` line (argv and working folder: each process's own).
inline std::string withoutInvocation(const std::string& text) {
  std::istringstream in(text);
  std::string line, out;
  while (std::getline(in, line)) {
    if (line.rfind("  \"invocation\": ", 0) != 0) out += line + "\n";
  }
  return out;
}

/// What the y6sim program printed and returned for `args` (stdout and stderr kept in `dir`).
struct CliResult {
  int exit_code = -1;
  std::string err, out;
};
inline CliResult runCli(const std::string& args, const std::filesystem::path& dir) {
  const std::filesystem::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = std::string(Y6SIM_BINARY) + " " + args + " > " + out.string() + " 2> " + err.string();
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, readFile(err.string()), readFile(out.string())};
}

/// The little-endian unsigned integer of `bytes` bytes at `at` of `b` (MCAP's integers).
inline std::uint64_t le(const std::string& b, std::size_t at, int bytes) {
  std::uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(b.at(at + static_cast<std::size_t>(i)));
  return v;
}

inline std::string sourcePath(const std::string& relative) { return std::string(Y6SIM_SOURCE_DIR) + "/" + relative; }

/// Reads the block `key` of a YAML text with `load(ConfigMap&)`, as if from `file`, and checks
/// that the text holds nothing else.
template <class Load>
auto loadBlockText(const std::string& text, const std::string& file, const std::string& key, Load load) {
  ConfigMap root(YAML::Load(text), file, "");
  ConfigMap m = root.map(key);
  auto result = load(m);
  root.finish();
  return result;
}

/// A malformed YAML block and the parts its ConfigError message must contain.
struct BadBlock {
  const char* yaml;
  const char* key;       ///< dotted key expected in the message
  const char* location;  ///< "file:line:" expected in the message
  const char* what;      ///< part of the explanation
};
inline void PrintTo(const BadBlock& b, std::ostream* os) { *os << b.key; }

/// Asserts that `load(yaml)` throws a ConfigError naming the key, the location and the rule.
template <class Load>
void expectRejected(Load load, const BadBlock& b) {
  try {
    load(b.yaml);
    ADD_FAILURE() << "accepted:\n" << b.yaml;
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_THAT(msg, ::testing::HasSubstr(b.key));
    EXPECT_THAT(msg, ::testing::HasSubstr(b.location));
    EXPECT_THAT(msg, ::testing::HasSubstr(b.what));
  }
}

/// The inner loop and every controller with the paper's gains file, after `overrides`
/// (e.g. {{"pid_fcu.MPC_XY_VEL_MAX", "6"}}).
inline ControllerSet paperControllers(const std::vector<ConfigOverride>& overrides = {}) {
  const std::string path = sourcePath("scenarios/controllers/paper_gains.yaml");
  const MergedYaml merged = loadMergedYaml(path, overrides);
  ConfigMap root(merged.root, path, "", merged.origins);
  ControllerSet set = loadControllerSet(root);
  root.finish();
  return set;
}

inline VehicleParams defaultVehicle() { return loadVehicleFile(sourcePath("scenarios/vehicles/y6_default.yaml")); }

}  // namespace y6sim::test
