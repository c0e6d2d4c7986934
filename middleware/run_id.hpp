#pragma once
// Run ids as the processes spell them on the command line and in logs: 1 to 16 hexadecimal
// digits, never 0. A run's launcher (`swarm run`, `swarm compose`) chooses one and gives it to
// the sim and every agent, which then take the sim's topics of that run only (docs/trust.md).
// No Fast DDS here: `swarm` uses it too.

#include <cstdint>
#include <optional>
#include <string>

namespace swarm::middleware {

/// `text` as a run id; nullopt: not 1-16 hex digits, or zero.
std::optional<std::uint64_t> parse_run_id(const std::string& text);
/// The run id in lower-case hex, no leading zeros (parse_run_id's inverse). `id` != 0.
std::string format_run_id(std::uint64_t id);
/// A fresh random run id (odd, so never 0), formatted.
std::string random_run_id();

}  // namespace swarm::middleware
