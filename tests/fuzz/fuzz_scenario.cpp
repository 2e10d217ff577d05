// libFuzzer target: the scenario loader and `validate` on arbitrary bytes.
//
// Each input is written as a scenario file into a private copy of scenarios/ (so that the
// corpus' includes such as vehicles/y6_default.yaml resolve) and validated as `y6sim validate`
// does. A refusal (ConfigError, std::invalid_argument) is the expected outcome of bad input;
// any other exception, a crash, a sanitizer report, a hang or runaway memory is a finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "y6sim/config/config.hpp"
#include "y6sim/scenario/scenario.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path& workDir() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("y6sim_fuzz_" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    fs::copy(fs::path(Y6SIM_SOURCE_DIR) / "scenarios", d, fs::copy_options::recursive);
    return d;
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = (workDir() / "fuzz_input.yaml").string();
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    // As `validate --seeds 1,2`: the nominal scenario, then the random parameters drawn.
    y6sim::validateFile(path, {}, {1, 2});
  } catch (const y6sim::ConfigError&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
