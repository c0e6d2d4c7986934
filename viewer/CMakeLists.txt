# The replay page (docs/viewer.md): viewer/page/ (HTML + CSS + plain JavaScript, no
# dependency) is embedded into swarm_replay at build time by embed_page.cmake;
# swarm_replay turns a run folder into OUT/replay.html.
set(SWARM_PAGE_FILES
  "${CMAKE_CURRENT_SOURCE_DIR}/page/replay.html"
  "${CMAKE_CURRENT_SOURCE_DIR}/page/replay.css"
  "${CMAKE_CURRENT_SOURCE_DIR}/page/replay.js")
set(SWARM_PAGE_CPP "${CMAKE_CURRENT_BINARY_DIR}/page_template_data.cpp")
add_custom_command(
  OUTPUT "${SWARM_PAGE_CPP}"
  COMMAND "${CMAKE_COMMAND}" "-DPAGE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/page"
          "-DOUTPUT=${SWARM_PAGE_CPP}" -P "${CMAKE_CURRENT_SOURCE_DIR}/embed_page.cmake"
  DEPENDS ${SWARM_PAGE_FILES} "${CMAKE_CURRENT_SOURCE_DIR}/embed_page.cmake"
  COMMENT "Embedding viewer/page/ into swarm_replay"
  VERBATIM)
# Part of the `swarm` command (like swarm_compose), not of the installed package.
add_library(swarm_replay STATIC replay.cpp page_data.cpp "${SWARM_PAGE_CPP}")
target_include_directories(swarm_replay PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_replay PUBLIC swarm_scenario nlohmann_json::nlohmann_json
  PRIVATE swarm_target_motion)
swarm_warnings(swarm_replay)

# The live view (docs/viewer.md "Live view"): the state of a running swarm fed by telemetry
# (no DDS here) and its HTTP server on 127.0.0.1 (Debian's cpp-httplib, libcpp-httplib-dev).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
add_library(swarm_live STATIC live_run.cpp live_server.cpp)
target_include_directories(swarm_live PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_live PUBLIC swarm_replay Threads::Threads PRIVATE PkgConfig::CPP_HTTPLIB)
swarm_warnings(swarm_live)
