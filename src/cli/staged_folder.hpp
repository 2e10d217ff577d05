// Replacing a batch folder's outputs whole (`y6sim merge` into a folder of an earlier merge,
// `y6sim check --update` into the baseline): the new outputs are written into a staging folder
// inside the batch folder, then swapped in while SIGINT, SIGTERM and SIGHUP are held, so that a
// signal, a full disk or a failed write before the swap leaves the old outputs as they were,
// and after it none of them remains beside the new ones (README, "Running a study on a cluster").
#pragma once

#include <atomic>
#include <csignal>
#include <string>

namespace y6sim::cli {

/// Whether `name`, an entry of a batch folder, is an output of the batch (runs/, scenarios/,
/// manifest.json, compare.csv, tables.md, summary.csv, pairs.csv, sweep_<scenario>.{csv,md},
/// sweep_<scenario>_timing.csv): what a swap replaces. check.md and check.junit.xml are the
/// report of a check, not the batch's, and stay.
bool isBatchOutputName(const std::string& name);

/// SIGINT, SIGTERM and SIGHUP set a flag for the guard's lifetime (the previous handlers after).
class SignalFlag {
 public:
  SignalFlag();
  ~SignalFlag();
  SignalFlag(const SignalFlag&) = delete;
  SignalFlag& operator=(const SignalFlag&) = delete;
  bool raised() const;
  /// std::runtime_error("interrupted ...") when a signal came: `what` names the command.
  void throwIfRaised(const std::string& what) const;

 private:
  struct sigaction old_int_ {}, old_term_ {}, old_hup_ {};
};

/// DIR/.y6sim-stage.<pid>/, made empty. Write the new outputs under path(), then commit(): with
/// the signals held, each batch output of DIR is moved into DIR/.y6sim-old.<pid>/, each entry
/// of the staging folder renamed into DIR, and the old ones removed. Without commit() (an
/// exception, a signal) the destructor removes the staging folder and DIR is unchanged. The
/// caller holds DIR's OutputLock.
class StagedFolder {
 public:
  explicit StagedFolder(const std::string& dir);
  ~StagedFolder();
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;
  const std::string& path() const { return stage_; }
  void commit();

 private:
  std::string dir_, stage_, old_;
  bool committed_ = false;
};

}  // namespace y6sim::cli
