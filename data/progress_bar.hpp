// A progress report on stderr for long runs: a redrawn bar when stderr is a terminal, otherwise
// one line per 10 % (or at least every 5 s) so logs stay readable.
//   ProgressBar bar("reading", n_videos);
//   for (...) bar.update(done, video_name);
//   bar.finish();
// Thread safety: not thread-safe; call from one thread (or under the caller's lock).
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdio>
#include <string>

namespace curbside::data {

class ProgressBar {
 public:
  // `out` defaults to stderr; `force_tty` overrides the isatty() test (tests).
  ProgressBar(std::string label, size_t total, std::FILE* out = nullptr, int force_tty = -1);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  void update(size_t done, const std::string& item = "");
  void finish();  // prints the final state once; the destructor calls it

 private:
  std::string label_;
  size_t total_;
  std::FILE* out_;
  bool tty_;
  bool finished_ = false;
  int last_decile_ = -1;
  size_t done_ = 0;
  std::chrono::steady_clock::time_point start_, last_print_;
};

}  // namespace curbside::data
