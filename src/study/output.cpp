#include "y6sim/study/output.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <limits>
#include <set>
#include <string_view>
#include <cstring>

#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "y6sim/config/config.hpp"

namespace y6sim {

namespace {
std::string errnoText(int err) { return std::strerror(err); }
constexpr long kUnwrittenLockAge_s = 10;  ///< an empty lock older than this was left by a killed writer (s)
}  // namespace

void writeFileAtomic(const std::string& path, const std::string& content) {
  const std::filesystem::path p(path);
  if (p.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(p.parent_path(), ec);
    if (ec) throw std::runtime_error("cannot create folder " + p.parent_path().string() + ": " + ec.message());
  }
  {
    // The rename below would replace whatever is there: a device (/dev/full), a FIFO or a
    // folder in the way is refused, never overwritten.
    std::error_code ec;
    const auto st = std::filesystem::status(p, ec);
    if (!ec && std::filesystem::exists(st) && !std::filesystem::is_regular_file(st)) {
      throw std::runtime_error("cannot write " + path + ": it exists and is not a regular file");
    }
  }
  // The temporary is created, never opened if it exists (O_EXCL) and never through a symlink
  // (O_NOFOLLOW): a file or a link planted at its name (to a file outside --out) is left alone
  // and the next name tried (`.tmp.<pid>`, then `.tmp.<pid>.1` to `.9`, within kMaxNameBytes' room).
  std::string tmp;
  int fd = -1;
  for (int attempt = 0; attempt < 10 && fd < 0; ++attempt) {
    tmp = path + ".tmp." + std::to_string(::getpid()) + (attempt ? "." + std::to_string(attempt) : "");
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd < 0 && errno != EEXIST) throw std::runtime_error("cannot write " + path + ": " + errnoText(errno));
  }
  if (fd < 0) {
    throw std::runtime_error("cannot write " + path + ": every temporary name (" + path + ".tmp." +
                             std::to_string(::getpid()) + "[.1-9]) is taken by another file");
  }
  auto fail = [&](int err) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw std::runtime_error("cannot write " + path + ": " + errnoText(err));
  };
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(errno);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 && errno != EINVAL) fail(errno);
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw std::runtime_error("cannot write " + path + ": " + errnoText(err));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw std::runtime_error("cannot write " + path + ": " + errnoText(err));
  }
}

void makeFolder(const std::string& path) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (!ec && !std::filesystem::is_directory(path, ec)) ec = std::make_error_code(std::errc::not_a_directory);
  if (ec) throw std::runtime_error("cannot create folder " + path + ": " + ec.message());
}

std::string outputPath(const std::string& out, const std::vector<std::string>& components) {
  if (out.empty()) throw std::invalid_argument("--out: must not be empty");
  std::string path = out;
  for (const auto& c : components) {
    if (const std::string problem = fileNameComponentProblem(c); !problem.empty()) {
      throw std::invalid_argument("output name '" + c + "': " + problem);
    }
    path += "/" + c;
  }
  return path;
}

OutputLock::OutputLock(const std::string& dir) {
  if (dir.empty()) throw std::invalid_argument("--out: must not be empty");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create folder " + dir + ": " + ec.message());
  path_ = dir + "/.y6sim.lock";
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  const std::string mine = std::to_string(::getpid()) + " " + host + "\n";
  long pid = 0;
  std::string their_host;
  for (int attempt = 0; attempt < 4; ++attempt) {
    const int fd = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd >= 0) {
      const bool ok = ::write(fd, mine.data(), mine.size()) == static_cast<ssize_t>(mine.size());
      ::close(fd);
      if (!ok) {
        ::unlink(path_.c_str());
        throw std::runtime_error("cannot write " + path_ + ": " + errnoText(errno));
      }
      return;
    }
    if (errno != EEXIST) throw std::runtime_error("cannot write " + path_ + ": " + errnoText(errno));
    // An existing lock is read and, when stale, removed under an flock of that very file, so
    // that two writers that both find it stale do not both replace it: the second one finds
    // that the file it holds is no longer the lock (another inode, or none) and looks again.
    const int rfd = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
    if (rfd < 0) {
      if (errno == ENOENT) continue;  // released meanwhile
      throw std::runtime_error("cannot read " + path_ + ": " + errnoText(errno));
    }
    ::flock(rfd, LOCK_EX);
    struct stat held {}, now {};
    if (::fstat(rfd, &held) != 0 || ::stat(path_.c_str(), &now) != 0 || held.st_ino != now.st_ino ||
        held.st_dev != now.st_dev) {
      ::close(rfd);
      continue;
    }
    char buf[512] = {};
    const ssize_t n = ::read(rfd, buf, sizeof buf - 1);
    std::istringstream in(std::string(buf, n > 0 ? static_cast<std::size_t>(n) : 0));
    pid = 0;
    their_host.clear();
    in >> pid >> their_host;
    // A lock without its "PID HOST" line is being written this instant, or was left by a writer
    // killed between creating and writing it: the latter once it is a few seconds old.
    const bool unwritten = !in && ::time(nullptr) - held.st_mtime > kUnwrittenLockAge_s;
    const bool stale = unwritten || (in && their_host == host && pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 &&
                                     errno == ESRCH);
    if (stale) ::unlink(path_.c_str());  // its process is gone
    ::close(rfd);
    if (!stale) break;
  }
  path_.clear();
  throw std::runtime_error(dir + " is in use by another y6sim (pid " + std::to_string(pid) + " on " +
                           (their_host.empty() ? "?" : their_host) + ", lock file " + dir +
                           "/.y6sim.lock): two writers would mix their results; use another --out, or remove "
                           "the lock file if that process is gone");
}

OutputLock::~OutputLock() { release(); }

void OutputLock::release() {
  if (!path_.empty()) ::unlink(path_.c_str());
  path_.clear();
}

std::string timeSeriesCsv(const TimeSeries& series) {
  std::string out;
  for (std::size_t i = 0; i < series.columns.size(); ++i) {
    if (i) out += ',';
    out += series.columns[i];
  }
  out += '\n';
  for (const auto& row : series.rows) {
    for (std::size_t i = 0; i < row.size(); ++i) {
      if (i) out += ',';
      out += formatNumber(row[i]);
    }
    out += '\n';
  }
  return out;
}

TimeSeries readTimeSeriesCsv(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw std::runtime_error(path + ": no time-series CSV there (a regular file)");
  const auto size = std::filesystem::file_size(path, ec);
  if (ec || size > kTimeSeriesCsvMaxBytes) {
    throw std::runtime_error(path + ": larger than the " + std::to_string(kTimeSeriesCsvMaxBytes >> 20) + " MiB a time series may have");
  }
  std::ifstream in(path, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in && !in.eof()) throw std::runtime_error(path + ": cannot be read");
  TimeSeries ts;
  std::size_t pos = 0;
  int line = 0;
  auto fail = [&](std::size_t col, const std::string& what, const std::string& got) {
    throw std::runtime_error(path + ":" + std::to_string(line) + ":" + std::to_string(col) + ": " + what +
                             (got.empty() ? "" : ", got " + got));
  };
  std::set<std::string> names;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    ++line;
    std::string_view row(text.data() + pos, end - pos);
    pos = end + 1;
    if (!row.empty() && row.back() == '\r') row.remove_suffix(1);
    if (row.empty()) continue;
    const bool header = ts.columns.empty();
    std::vector<double> values;
    std::size_t at = 0;
    while (true) {
      const std::size_t comma = row.find(',', at);
      const std::string_view cell = row.substr(at, comma == std::string_view::npos ? std::string_view::npos : comma - at);
      if (header) {
        const std::string name(cell);
        if (name.empty()) fail(at + 1, "an empty column name", "");
        if (!names.insert(name).second) fail(at + 1, "a column named twice", name);
        ts.columns.push_back(name);
      } else {
        double v = 0.0;
        if (cell == "nan") {
          v = std::numeric_limits<double>::quiet_NaN();
        } else if (cell == "inf" || cell == "-inf") {
          v = cell == "inf" ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity();
        } else {
          const auto r = std::from_chars(cell.data(), cell.data() + cell.size(), v);
          if (r.ec != std::errc() || r.ptr != cell.data() + cell.size()) fail(at + 1, "not a number", "'" + std::string(cell) + "'");
        }
        values.push_back(v);
      }
      if (comma == std::string_view::npos) break;
      at = comma + 1;
    }
    if (header) continue;
    if (values.size() != ts.columns.size()) {
      fail(1, std::to_string(ts.columns.size()) + " values (one per column of the header)", std::to_string(values.size()));
    }
    ts.rows.push_back(std::move(values));
  }
  if (ts.columns.empty()) throw std::runtime_error(path + ":1:1: no header line");
  return ts;
}

std::string jsonString(const std::string& text) {
  // Invalid UTF-8 (names are checked at validate, messages may quote any bytes) is replaced
  // byte by byte by U+FFFD, so the JSON stays valid.
  std::string s;
  for (std::size_t i = 0; i < text.size();) {
    std::size_t len = 1;
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0xF0) len = 4; else if (c >= 0xE0) len = 3; else if (c >= 0xC0) len = 2;
    if (c >= 0x80 && !(c >= 0xC0 && isValidUtf8(text.substr(i, len)))) {
      s += "\xEF\xBF\xBD";
      ++i;
      continue;
    }
    s.append(text, i, len);
    i += len;
  }
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

}  // namespace y6sim
