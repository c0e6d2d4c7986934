#pragma once
// The `swarm` command's logger: spdlog logger "swarm" on stderr. Info lines are the message
// alone; warnings and errors get a "warning: " / "error: " prefix (the pattern's job, not the
// caller's), e.g. log().error("cannot create {}", dir) -> "error: cannot create out/x".

#include <spdlog/logger.h>

namespace swarm::cli {

/// The logger, created (and registered as "swarm") on first use. Thread-safe.
spdlog::logger& log();

}  // namespace swarm::cli
