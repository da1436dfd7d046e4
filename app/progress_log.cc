#include "progress_log.h"

#include <memory>

#include <spdlog/spdlog.h>

namespace app {

bool ProgressThrottle::Due(int done, int total, Clock::time_point now) {
  if (!started_) {
    started_ = true;
    last_ = now;
    return false;
  }
  if (now - last_ >= every_ || (done >= total && logged_)) {
    last_ = now;
    logged_ = true;
    return true;
  }
  return false;
}

std::function<void(int, int)> CountedProgressLog(std::function<std::string(int, int)> line) {
  auto throttle = std::make_shared<ProgressThrottle>(std::chrono::seconds(2));
  return [throttle, line = std::move(line)](int done, int total) {
    const bool due = throttle->Due(done, total, ProgressThrottle::Clock::now());
    spdlog::log(due ? spdlog::level::info : spdlog::level::debug, "{}", line(done, total));
  };
}

}  // namespace app
