#include "cli/staged_folder.hpp"

#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <utility>
#include <vector>

namespace fs = std::filesystem;

namespace y6sim::cli {

bool isBatchOutputName(const std::string& name) {
  for (const char* fixed : {"runs", "scenarios", "manifest.json", "compare.csv", "tables.md", "summary.csv", "pairs.csv"}) {
    if (name == fixed) return true;
  }
  const auto ends = [&name](const std::string& tail) {
    return name.size() > tail.size() && name.compare(name.size() - tail.size(), tail.size(), tail) == 0;
  };
  return name.rfind("sweep_", 0) == 0 && (ends(".csv") || ends(".md"));
}

namespace {

std::atomic<bool> g_signal{false};  // lock-free: async-signal-safe
extern "C" void onSignal(int) { g_signal.store(true); }

/// SIGINT, SIGTERM and SIGHUP held (delivered when released) for the guard's lifetime.
class HeldSignals {
 public:
  HeldSignals() {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    sigaddset(&set, SIGHUP);
    ::sigprocmask(SIG_BLOCK, &set, &old_);
  }
  ~HeldSignals() { ::sigprocmask(SIG_SETMASK, &old_, nullptr); }
  HeldSignals(const HeldSignals&) = delete;
  HeldSignals& operator=(const HeldSignals&) = delete;

 private:
  sigset_t old_{};
};

}  // namespace

SignalFlag::SignalFlag() {
  g_signal.store(false);
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  ::sigaction(SIGINT, &sa, &old_int_);
  ::sigaction(SIGTERM, &sa, &old_term_);
  ::sigaction(SIGHUP, &sa, &old_hup_);
}

SignalFlag::~SignalFlag() {
  ::sigaction(SIGINT, &old_int_, nullptr);
  ::sigaction(SIGTERM, &old_term_, nullptr);
  ::sigaction(SIGHUP, &old_hup_, nullptr);
}

bool SignalFlag::raised() const { return g_signal.load(); }

void SignalFlag::throwIfRaised(const std::string& what) const {
  if (raised()) throw std::runtime_error(what + ": interrupted by a signal before the swap; the folder is as it was");
}

StagedFolder::StagedFolder(const std::string& dir) : dir_(dir) {
  const std::string pid = std::to_string(::getpid());
  stage_ = (fs::path(dir) / (".y6sim-stage." + pid)).string();
  old_ = (fs::path(dir) / (".y6sim-old." + pid)).string();
  std::error_code ec;
  fs::remove_all(stage_, ec);  // left by a killed process of the same pid (a symlink: the link only)
  if (!fs::create_directory(stage_, ec) || ec) {
    throw std::runtime_error("cannot create the staging folder " + stage_ + ": " +
                             (ec ? ec.message() : std::string("it exists")));
  }
}

StagedFolder::~StagedFolder() {
  std::error_code ec;
  if (!committed_) fs::remove_all(stage_, ec);
}

void StagedFolder::commit() {
  const HeldSignals held;  // a SIGTERM now waits until the folder is whole again
  std::error_code ec;
  fs::remove_all(old_, ec);
  if (!fs::create_directory(old_, ec) || ec) {
    throw std::runtime_error("cannot create " + old_ + ": " + (ec ? ec.message() : std::string("it exists")) +
                             " (the folder is unchanged)");
  }
  std::vector<std::string> moved_out, moved_in;
  const auto undo = [&]() {
    std::error_code e;
    for (const auto& name : moved_in) fs::rename(fs::path(dir_) / name, fs::path(stage_) / name, e);
    for (const auto& name : moved_out) fs::rename(fs::path(old_) / name, fs::path(dir_) / name, e);
    fs::remove_all(old_, e);
  };
  try {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) {
      const std::string name = e.path().filename().string();
      if (isBatchOutputName(name)) names.push_back(name);
    }
    for (const auto& name : names) {
      fs::rename(fs::path(dir_) / name, fs::path(old_) / name);
      moved_out.push_back(name);
    }
    std::vector<std::string> staged;
    for (const auto& e : fs::directory_iterator(stage_)) staged.push_back(e.path().filename().string());
    for (const auto& name : staged) {
      fs::rename(fs::path(stage_) / name, fs::path(dir_) / name);
      moved_in.push_back(name);
    }
  } catch (const fs::filesystem_error& e) {
    undo();
    throw std::runtime_error("cannot swap the new outputs into " + dir_ + ": " + e.code().message() +
                             " (the folder is as it was)");
  }
  committed_ = true;
  fs::remove(stage_, ec);
  fs::remove_all(old_, ec);
  if (ec) std::cerr << "warning: cannot remove the replaced outputs " << old_ << ": " << ec.message() << '\n';
}

}  // namespace y6sim::cli
