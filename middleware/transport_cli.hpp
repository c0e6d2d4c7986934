#pragma once
// THE command-line definition of the transport options (swarm-sim, swarm-agent, custom agents,
// `swarm run`, `swarm compose`): --domain, --dds-interface, --dds-peer, --dds-profile,
// --dds-profile-name, --dds-shm, --dds-max-participants, --dds-discovery, --dds-socket-buffer.
// TransportOptions::to_args() writes the same flags.

#include <CLI/CLI.hpp>
#include <vector>

#include "middleware/transport_options.hpp"

namespace swarm::middleware {

/// Adds every transport option to `app`; parsing sets `options` (which must outlive
/// app.parse()); the mode follows from --dds-interface / --dds-profile (exclusive). Returns
/// the options added (e.g. for another flag to exclude them). Ranges, IPv4 syntax and the
/// profile file's existence are checked by CLI11; call validate(options) after parsing for
/// the rest.
std::vector<CLI::Option*> add_transport_options(CLI::App& app, TransportOptions& options);

/// Only --domain (for commands that choose the rest of the transport themselves).
CLI::Option* add_domain_option(CLI::App& app, TransportOptions& options);

}  // namespace swarm::middleware
