#include "app/task/progress.h"

#include <algorithm>
#include <cstdio>

#include "base/report.h"

namespace agrl::task {

ProgressLine::ProgressLine(std::string what, long total)
    : ProgressLine(std::move(what), total, base::Report().interactive()) {}

ProgressLine::ProgressLine(std::string what, long total, bool enabled)
    : what_(std::move(what)),
      total_(std::max(1L, total)),
      enabled_(enabled),
      start_(std::chrono::steady_clock::now()),
      last_(start_ - std::chrono::seconds(1)) {}

ProgressLine::~ProgressLine() { Done(); }

std::string ProgressLine::Format(const std::string& what, long done, long total, double seconds,
                                 const std::string& extra) {
  total = std::max(1L, total);
  done = std::clamp(done, 0L, total);
  const int filled = static_cast<int>(30 * done / total);
  char eta[32] = "--:--";
  if (done > 0 && seconds > 0) {
    const long left =
        static_cast<long>(seconds / static_cast<double>(done) * static_cast<double>(total - done));
    std::snprintf(eta, sizeof eta, "%ld:%02ld", left / 60, left % 60);
  }
  char line[320];
  std::snprintf(line, sizeof line, "[%-30s] %ld/%ld %s%s%s  ETA %s",
                std::string(static_cast<size_t>(filled), '#').c_str(), done, total, what.c_str(),
                extra.empty() ? "" : "  ", extra.c_str(), eta);
  return line;
}

void ProgressLine::Update(long done, const std::string& extra) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (done < total_ && now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  const double s = std::chrono::duration<double>(now - start_).count();
  base::Report().Status(Format(what_, done, total_, s, extra));
  drawn_ = true;
}

void ProgressLine::Done() {
  if (!drawn_) return;
  base::Report().Status("");
  drawn_ = false;
}

}  // namespace agrl::task
