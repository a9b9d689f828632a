#include "pipeline/config/diagnostics.h"

#include <algorithm>
#include <numeric>

#include "core/text_format.h"

namespace fleetmap::pipeline {
namespace {

std::string Join(const std::vector<Diagnostic>& d) {
  std::string out;
  for (size_t i = 0; i < d.size(); ++i) {
    if (i) out += "\n";
    out += d[i].ToString();
  }
  return out;
}

size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  std::iota(prev.begin(), prev.end(), 0);
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1,
                         prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

}  // namespace

std::string Diagnostic::ToString() const {
  std::string out = file;
  if (line > 0) out += ":" + std::to_string(line);
  out += ": ";
  if (!key.empty()) out += Printable(key, 200) + ": ";  // a key is whatever the file says
  return out + message;
}

ConfigError::ConfigError(std::vector<Diagnostic> diagnostics)
    : Error(ErrorSource::kConfig, Join(diagnostics), ExitCode::kBadInput),
      diagnostics_(std::move(diagnostics)) {}

std::string DidYouMean(const std::string& word,
                       const std::vector<std::string>& candidates) {
  std::string best;
  // Bounded: no suggestion for a word longer than any key or name could be,
  // and none for a candidate whose length alone puts it too far away.
  if (word.size() > 64) return best;
  size_t best_d = std::max<size_t>(2, word.size() / 3) + 1;
  for (const std::string& c : candidates) {
    const size_t gap = c.size() > word.size() ? c.size() - word.size() : word.size() - c.size();
    if (gap >= best_d || c.size() > 64) continue;
    const size_t d = EditDistance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

}  // namespace fleetmap::pipeline
