#include "pipeline/progress.h"

#include <unistd.h>

#include <iostream>

#include "core/text_format.h"

namespace fleetmap::pipeline {

ProgressPrinter::ProgressPrinter(std::ostream& out, std::string label, std::string unit)
    : out_(out),
      label_(std::move(label)),
      unit_(std::move(unit)),
      terminal_(&out == &std::cout && isatty(STDOUT_FILENO)),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

ProgressFn ProgressPrinter::Fn() {
  return [this](long long done, long long total) { Update(done, total); };
}

void ProgressPrinter::Update(long long done, long long total) {
  if (total <= 0) return;
  std::lock_guard<std::mutex> lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
  if (!started_) {
    started_ = true;
    start_ = last_ = now;
  }
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double fraction = static_cast<double>(done) / total;
  const double eta = fraction > 0 ? elapsed * (1 - fraction) / fraction : 0.0;
  const std::string text = label_ + ": " + Fixed(100 * fraction, 0) + " % (" +
                           std::to_string(done) + "/" + std::to_string(total) + " " + unit_ +
                           "), " + (done < total ? "ETA " + Fixed(eta, 0) + " s" : "done in " + Fixed(elapsed, 1) + " s");
  if (terminal_) {
    if (done < total && std::chrono::duration<double>(now - last_).count() < 0.5) return;
    last_ = now;
    out_ << "\r" << text << "   " << (done >= total ? "\n" : "") << std::flush;
    return;
  }
  const int quarter = static_cast<int>(4 * fraction);
  if (quarter <= last_quarter_) return;
  last_quarter_ = quarter;
  out_ << text << "\n";
}

}  // namespace fleetmap::pipeline
