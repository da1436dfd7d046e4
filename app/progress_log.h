// Progress of a counted step (the bootstrap's pairs, the MI's half-samples) in the log. A quick step's
// twenty lines within a second say nothing a user needs; a long one's should keep coming.
#pragma once

#include <chrono>
#include <functional>
#include <string>

namespace app {

// Which items of a counted step get an info line: one once `every` has passed since the last
// line (or since the first item was done), and the last item if an earlier one had a line. A
// step that ends within `every` of its first item gets none.
class ProgressThrottle {
 public:
  using Clock = std::chrono::steady_clock;
  explicit ProgressThrottle(Clock::duration every) : every_(every) {}
  bool Due(int done, int total, Clock::time_point now);

 private:
  Clock::duration every_;
  Clock::time_point last_{};
  bool started_ = false, logged_ = false;
};

// A progress callback for a counted step: `line(done, total)` at info level when a throttle of
// 2 s says so, and at debug level (`-v`) for every item.
std::function<void(int done, int total)> CountedProgressLog(std::function<std::string(int done, int total)> line);

}  // namespace app
