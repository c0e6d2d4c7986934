#include "middleware/run_id.hpp"

#include <cstdio>
#include <random>

namespace swarm::middleware {

std::optional<std::uint64_t> parse_run_id(const std::string& text) {
  if (text.empty() || text.size() > 16) return std::nullopt;
  std::uint64_t v = 0;
  for (char c : text) {
    const int d = c >= '0' && c <= '9' ? c - '0'
                  : c >= 'a' && c <= 'f' ? c - 'a' + 10
                  : c >= 'A' && c <= 'F' ? c - 'A' + 10 : -1;
    if (d < 0) return std::nullopt;
    v = v * 16 + static_cast<std::uint64_t>(d);
  }
  if (v == 0) return std::nullopt;
  return v;
}

std::string format_run_id(std::uint64_t id) {
  char text[17];
  std::snprintf(text, sizeof text, "%llx", static_cast<unsigned long long>(id));
  return text;
}

std::string random_run_id() {
  std::random_device rd;
  return format_run_id((static_cast<std::uint64_t>(rd()) << 32 | rd()) | 1u);
}

}  // namespace swarm::middleware
