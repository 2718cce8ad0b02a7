// A progress bar with the time left, on standard error, for long runs.
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>

namespace ftalloc::cli {

class ProgressBar {
 public:
  // Draws nothing unless `enabled` (the caller decides: stderr is a TTY, or --progress); `label`
  // (e.g. "ftalloc report: simulate ") precedes the bar.
  ProgressBar(std::int64_t total, bool enabled, std::string label = "")
      : total_(total), enabled_(enabled), label_(std::move(label)) {}

  // Redraws at most every 0.2 s, and always for the last unit.
  void Update(std::int64_t done) {
    if (!enabled_) return;
    const auto now = Clock::now();
    if (done < total_ && now - last_draw_ < std::chrono::milliseconds(200)) return;
    last_draw_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double fraction = total_ > 0 ? static_cast<double>(done) / static_cast<double>(total_) : 1.0;
    // Time left = elapsed × remaining / done, the rate so far.
    const double left = done > 0 ? elapsed * static_cast<double>(total_ - done) / static_cast<double>(done) : 0.0;
    constexpr int kWidth = 30;
    char bar[kWidth + 1];
    const int filled = static_cast<int>(fraction * kWidth);
    for (int i = 0; i < kWidth; ++i) bar[i] = i < filled ? '#' : '.';
    bar[kWidth] = '\0';
    std::fprintf(stderr, "\r%s[%s] %lld/%lld %5.1f%%  %s elapsed  %s%s left ", label_.c_str(), bar, static_cast<long long>(done),
                 static_cast<long long>(total_), 100.0 * fraction, Clock_(elapsed).text, done > 0 ? "" : "~",
                 done > 0 ? Clock_(left).text : "--:--");
    if (done >= total_) std::fputc('\n', stderr);
    std::fflush(stderr);
  }

 private:
  using Clock = std::chrono::steady_clock;
  struct Clock_ {
    explicit Clock_(double seconds) {
      const long long s = static_cast<long long>(seconds + 0.5);
      std::snprintf(text, sizeof text, "%02lld:%02lld:%02lld", s / 3600, s / 60 % 60, s % 60);
    }
    char text[32];
  };
  std::int64_t total_;
  bool enabled_;
  std::string label_;
  Clock::time_point start_ = Clock::now();
  Clock::time_point last_draw_{};
};

}  // namespace ftalloc::cli
