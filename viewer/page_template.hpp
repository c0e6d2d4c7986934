#pragma once
// The replay page template: viewer/page/replay.html with replay.css and replay.js inlined,
// embedded at build time by viewer/embed_page.cmake. It holds one marker, @SWARM_REPLAY_DATA@,
// where render_replay_html() puts the run's data (JSON).

#include <string_view>

namespace swarm::viewer {

/// The whole template text (HTML, CSS and JavaScript; nothing is fetched when it loads).
std::string_view page_template();

}  // namespace swarm::viewer
