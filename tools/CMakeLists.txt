# Child processes: swarm_process (tools/process/process.hpp).
add_subdirectory(process)

# The `swarm` command and the plotting script.
# `swarm compose` (the Docker Compose generator) is a library of its own for its unit test
# (tests/tools/compose_test.cpp); it is part of the command, not of the installed package.
add_library(swarm_compose STATIC swarm/compose.cpp)
target_include_directories(swarm_compose PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_compose PUBLIC swarm_scenario swarm_output_folder swarm_transport_options
  swarm_run_id)
swarm_warnings(swarm_compose)

add_executable(swarm swarm/main.cpp swarm/commands.cpp swarm/launcher.cpp swarm/log.cpp)
target_include_directories(swarm PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm PRIVATE swarm_compose swarm_in_process_run swarm_scenario swarm_process
  swarm_sim_progress swarm_transport_cli swarm_topic_table swarm_replay CLI11::CLI11 spdlog::spdlog)
target_compile_definitions(swarm PRIVATE
  SWARM_PLOT_SCRIPT_SOURCE="${CMAKE_CURRENT_SOURCE_DIR}/plot_run.py"
  SWARM_PLOT_SCRIPT_INSTALLED="${CMAKE_INSTALL_FULL_DATADIR}/dds_swarm/plot_run.py")
# `swarm watch` / `swarm run --view` (docs/viewer.md "Live view") read the swarm over DDS.
if(SWARM_BUILD_DDS)
  target_sources(swarm PRIVATE swarm/watch.cpp)
  target_link_libraries(swarm PRIVATE swarm_dds_node swarm_conversions)
else()
  target_sources(swarm PRIVATE swarm/watch_unavailable.cpp)
endif()
target_link_libraries(swarm PRIVATE swarm_live)
swarm_warnings(swarm)
set_target_properties(swarm PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS swarm RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES plot_run.py DESTINATION ${CMAKE_INSTALL_DATADIR}/dds_swarm)

# `swarm run` (the launcher) starts swarm-sim and swarm-agent from its own folder, so building
# `swarm` builds them too, if they exist (not with -DSWARM_BUILD_DDS=OFF). They are defined in
# directories added after this one, hence the check deferred to the end of the top-level
# CMakeLists.txt.
function(swarm_depend_on_processes)
  foreach(process swarm-sim swarm-agent)
    if(TARGET ${process})
      add_dependencies(swarm ${process})
    endif()
  endforeach()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL swarm_depend_on_processes)
