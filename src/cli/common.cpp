#include <unistd.h>

#include <cstdio>
#include <sstream>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "y6sim/config/config.hpp"
#include "y6sim/model/version.hpp"

namespace y6sim::cli {
namespace {
std::vector<std::string> g_command_line;
}  // namespace

void setCommandLine(int argc, const char* const* argv) { g_command_line.assign(argv, argv + argc); }

const std::vector<std::string>& commandLine() { return g_command_line; }

std::string invocationJson(const std::string& shard) {
  nlohmann::json j;
  j["argv"] = g_command_line;
  std::error_code ec;
  j["cwd"] = std::filesystem::current_path(ec).string();
  j["version"] = Y6SIM_VERSION;
  j["build"] = buildId();
  j["revision"] = Y6SIM_REVISION;
  j["shard"] = shard.empty() ? nlohmann::json() : nlohmann::json(shard);
  return j.dump();
}

bool foldersOverlap(const std::string& a, const std::string& b) {
  namespace fs = std::filesystem;
  const fs::path ca = fs::weakly_canonical(a), cb = fs::weakly_canonical(b);
  const auto inside = [](const fs::path& outer, const fs::path& inner) {
    auto o = outer.begin(), i = inner.begin();
    for (; o != outer.end() && i != inner.end(); ++o, ++i) {
      if (o->empty()) break;  // a trailing '/' of outer
      if (*o != *i) return false;
    }
    return o == outer.end() || o->empty();
  };
  return inside(ca, cb) || inside(cb, ca);
}

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

Progress::Progress(std::size_t total) : total_(total), tty_(::isatty(STDERR_FILENO) != 0) {}

void Progress::done(const std::string& what) {
  ++count_;
  if (tty_) {
    std::fprintf(stderr, "\r[%zu/%zu] %-60s", count_, total_, printableText(what).c_str());
    std::fflush(stderr);
  }
}

void Progress::finish() {
  if (tty_ && count_ > 0) std::fprintf(stderr, "\n");
}

}  // namespace y6sim::cli
