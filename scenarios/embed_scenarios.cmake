# cmake -DSCENARIO_DIR=<dir> -DOUTPUT=<file.cpp> -P embed_scenarios.cmake
#
# Writes a C++ source that defines swarm::builtin::builtin_scenarios() (declared in
# scenarios/builtin_scenarios.hpp): one {name, text} entry per SCENARIO_DIR/*.yaml, sorted
# by name, each text embedded verbatim as a raw string literal.
cmake_minimum_required(VERSION 3.25)

if(NOT SCENARIO_DIR OR NOT OUTPUT)
  message(FATAL_ERROR "usage: cmake -DSCENARIO_DIR=<dir> -DOUTPUT=<file.cpp> -P embed_scenarios.cmake")
endif()

# The raw-string delimiter; a scenario file must not contain the closing sequence `)d"`.
set(delim "swarm_yaml")

file(GLOB files LIST_DIRECTORIES false "${SCENARIO_DIR}/*.yaml")
list(SORT files)

set(entries "")
foreach(f IN LISTS files)
  get_filename_component(name "${f}" NAME_WLE)
  if(NOT name MATCHES "^[A-Za-z0-9_][A-Za-z0-9_.-]*$")
    message(FATAL_ERROR "${f}: scenario file names may use only letters, digits, '_', '-' and '.'")
  endif()
  file(READ "${f}" text)
  string(FIND "${text}" ")${delim}\"" clash)
  if(NOT clash EQUAL -1)
    message(FATAL_ERROR "${f}: contains the raw-string terminator ')${delim}\"'; "
                        "change the delimiter in scenarios/embed_scenarios.cmake")
  endif()
  string(APPEND entries "    {\"${name}\", R\"${delim}(${text})${delim}\"},\n")
endforeach()

set(out "// Generated from scenarios/*.yaml by scenarios/embed_scenarios.cmake. Do not edit.\n")
string(APPEND out "#include \"scenarios/builtin_scenarios.hpp\"\n\n")
string(APPEND out "namespace swarm::builtin {\n\n")
if(entries STREQUAL "")
  string(APPEND out "std::span<const BuiltinScenario> builtin_scenarios() { return {}; }\n")
else()
  string(APPEND out "namespace {\nconstexpr BuiltinScenario kScenarios[] = {\n${entries}};\n}  // namespace\n\n")
  string(APPEND out "std::span<const BuiltinScenario> builtin_scenarios() { return kScenarios; }\n")
endif()
string(APPEND out "\n}  // namespace swarm::builtin\n")

# Write through a temporary so an unchanged table keeps its timestamp (no needless rebuild).
file(WRITE "${OUTPUT}.tmp" "${out}")
file(COPY_FILE "${OUTPUT}.tmp" "${OUTPUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUTPUT}.tmp")
