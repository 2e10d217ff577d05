#include <unistd.h>

#include <cstdio>
#include <sstream>

#include "cli/commands.hpp"

namespace y6sim::cli {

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
    std::fprintf(stderr, "\r[%zu/%zu] %-60s", count_, total_, what.c_str());
    std::fflush(stderr);
  }
}

void Progress::finish() {
  if (tty_ && count_ > 0) std::fprintf(stderr, "\n");
}

}  // namespace y6sim::cli
