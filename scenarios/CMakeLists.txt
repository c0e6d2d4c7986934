# Owned by the scenario loader: embeds scenarios/*.yaml into swarm_builtin_scenarios.
#
# At build time embed_scenarios.cmake turns every *.yaml of this folder into one
# {name, text} entry (raw string literal) of a generated .cpp. The custom command depends on
# each .yaml, so editing one rebuilds the table; CONFIGURE_DEPENDS re-globs on every build,
# so adding or removing a file is picked up too.
file(GLOB SWARM_SCENARIO_FILES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.yaml")

set(SWARM_BUILTIN_SCENARIOS_CPP "${CMAKE_CURRENT_BINARY_DIR}/builtin_scenarios_data.cpp")
add_custom_command(
  OUTPUT "${SWARM_BUILTIN_SCENARIOS_CPP}"
  COMMAND "${CMAKE_COMMAND}" "-DSCENARIO_DIR=${CMAKE_CURRENT_SOURCE_DIR}"
          "-DOUTPUT=${SWARM_BUILTIN_SCENARIOS_CPP}"
          -P "${CMAKE_CURRENT_SOURCE_DIR}/embed_scenarios.cmake"
  DEPENDS ${SWARM_SCENARIO_FILES} "${CMAKE_CURRENT_SOURCE_DIR}/embed_scenarios.cmake"
  COMMENT "Embedding scenarios/*.yaml into swarm_builtin_scenarios"
  VERBATIM)

swarm_add_library(swarm_builtin_scenarios
  SOURCES "${SWARM_BUILTIN_SCENARIOS_CPP}" "${CMAKE_CURRENT_SOURCE_DIR}/builtin_scenarios.hpp")
