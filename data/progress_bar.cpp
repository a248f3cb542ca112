#include "curbside/data/progress_bar.hpp"

#include <unistd.h>

#include <algorithm>

namespace curbside::data {

ProgressBar::ProgressBar(std::string label, size_t total, std::FILE* out, int force_tty)
    : label_(std::move(label)), total_(total), out_(out != nullptr ? out : stderr) {
  tty_ = force_tty >= 0 ? force_tty != 0 : isatty(fileno(out_)) != 0;
  start_ = last_print_ = std::chrono::steady_clock::now();
}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::update(size_t done, const std::string& item) {
  if (finished_) return;
  done_ = std::min(done, total_);
  const auto now = std::chrono::steady_clock::now();
  const double elapsed_s = std::chrono::duration<double>(now - start_).count();
  const double frac = total_ == 0 ? 1.0 : static_cast<double>(done_) / static_cast<double>(total_);
  if (tty_) {
    if (done_ != total_ && now - last_print_ < std::chrono::milliseconds(100)) return;
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(frac * kWidth);
    std::string bar(static_cast<size_t>(filled), '#');
    bar.resize(kWidth, '.');
    std::fprintf(out_, "\r%s [%s] %zu/%zu %5.1fs %-24.24s", label_.c_str(), bar.c_str(), done_, total_, elapsed_s,
                 item.c_str());
    std::fflush(out_);
    last_print_ = now;
    return;
  }
  const int decile = static_cast<int>(frac * 10);
  if (decile > last_decile_ || now - last_print_ >= std::chrono::seconds(5)) {
    std::fprintf(out_, "%s: %zu/%zu (%d%%) %.1fs%s%s\n", label_.c_str(), done_, total_, static_cast<int>(frac * 100),
                 elapsed_s, item.empty() ? "" : " ", item.c_str());
    std::fflush(out_);
    last_decile_ = decile;
    last_print_ = now;
  }
}

void ProgressBar::finish() {
  if (finished_) return;
  if (tty_) {
    update(done_);
    std::fputc('\n', out_);
    std::fflush(out_);
  }
  finished_ = true;
}

}  // namespace curbside::data
