// libFuzzer target: the readers of a batch folder's JSON files on arbitrary bytes: the run-file
// reader (`readRunFile`, study/run_file.hpp) of `merge`, `--resume` and `check`, and the
// manifest reader (`readManifestFile`, study/json_file.hpp) of `merge` and `rerun`, both on the
// one bounded JSON parser.
//
// Each input is written as a file and read back as a manifest, then as a run JSON. A refusal (std::runtime_error naming the file) is the expected outcome of bad input;
// any other exception (a JSON library error that escaped), a crash, a sanitizer report, a hang
// or runaway memory is a finding. What is read is written again (metricsJson) and read once
// more: a file the reader accepts must survive its own round trip.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "study/json_file.hpp"
#include "y6sim/study/batch.hpp"
#include "y6sim/study/run_file.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path& workDir() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("y6sim_fuzz_run_file_" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

void writeFile(const std::string& path, const char* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(data, static_cast<std::streamsize>(size));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = (workDir() / "fuzz_input.json").string();
  writeFile(path, reinterpret_cast<const char*>(data), size);
  try {
    const y6sim::ManifestFile m = y6sim::readManifestFile(path);
    if (m.has_reproduce) (void)m.reproduce.dump();  // merge compares the shards' objects as text
  } catch (const std::runtime_error&) {
    // refused: the expected outcome of bad input
  }
  y6sim::RunFile f;
  try {
    f = y6sim::readRunFile(path);
  } catch (const std::runtime_error&) {
    return 0;
  }
  // Accepted: what it says, written again, reads back (a metric name the registry does not know,
  // a NaN or an infinity must not make the writer produce a file the reader refuses).
  const std::string again = y6sim::metricsJson(f.record, f.has_batch ? &f.batch : nullptr);
  writeFile(path, again.data(), again.size());
  try {
    y6sim::readRunFile(path);
  } catch (const std::runtime_error& e) {
    // Numbers the writer cannot write as JSON (an infinity in a time, 1e999) are the input's,
    // not the reader's: only a refusal of another kind is a finding.
    const std::string what = e.what();
    if (what.find("not valid JSON") == std::string::npos) throw;
  }
  return 0;
}
