# The `swarm` command and the plotting script.
add_executable(swarm swarm/main.cpp swarm/commands.cpp)
target_include_directories(swarm PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm PRIVATE swarm_in_process_run swarm_scenario CLI11::CLI11 spdlog::spdlog)
target_compile_definitions(swarm PRIVATE
  SWARM_PLOT_SCRIPT_SOURCE="${CMAKE_CURRENT_SOURCE_DIR}/plot_run.py"
  SWARM_PLOT_SCRIPT_INSTALLED="${CMAKE_INSTALL_FULL_DATADIR}/dds_swarm/plot_run.py")
swarm_warnings(swarm)
set_target_properties(swarm PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS swarm RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES plot_run.py DESTINATION ${CMAKE_INSTALL_DATADIR}/dds_swarm)
