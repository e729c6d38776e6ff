# engine: one static library per module (issue 18), each linking only the
# modules it may use, so the layering of the README is the linker's:
#
#   core            errors, CSV, atomic files, provenance, plots (no Eigen)
#   terramechanics  core                  (knows nothing of multibody systems)
#   terrain         core
#   multibody       core                  (Appendix B engine)
#   wheelsoil       terramechanics terrain multibody
#   rovers          wheelsoil (and through it every module above)
#
# `rover::engine` (target `engine`) is the INTERFACE aggregate of all six: the
# other libraries, tools, tests and benchmarks link it as before.
# Sources are globbed per module folder (src/<module>/**.cpp): a new file in a
# folder lands in that module's library; re-run cmake.
#
# internal/ holds headers that in-tree code shares but the installed package
# does not ship, because toml++ or CLI11 types appear in them:
# rover/core/TomlFields.hpp (target rover_toml_fields, for the TOML readers)
# and rover/core/CommandLine.hpp (target rover_cli, for the tools); also
# rover/core/FileSync.hpp (AtomicFile's fsync and temporary-name counter,
# shared with the plot batch inside core).

function(rover_engine_module module)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${module}/*.cpp)
  add_library(rover_${module} STATIC ${sources} ${ARGN})
  add_library(rover::${module} ALIAS rover_${module})
  set_target_properties(rover_${module} PROPERTIES EXPORT_NAME ${module} OUTPUT_NAME rover_${module})
  target_include_directories(rover_${module} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
  target_link_libraries(rover_${module} PRIVATE $<BUILD_INTERFACE:rover_warnings>)
  # No errno from libm: lets GCC fuse sin/cos into sincos and vectorize.
  target_compile_options(rover_${module} PRIVATE -fno-math-errno)
  if(module MATCHES "^(terramechanics|multibody|wheelsoil)$")
    # The modules whose code runs in every simulation step stay at -O3 when the
    # rest of a Release build is -O2 (ROVER_RELEASE_O2, top-level CMakeLists.txt),
    # and compile file by file: in a unity batch GCC stops inlining the 3x3
    # products of the constraint rows (RevoluteLock::evaluate, pointRows) and
    # rover_sim executes 1.1 % more instructions (README, Build time).
    if(ROVER_RELEASE_O2)
      target_compile_options(rover_${module} PRIVATE $<$<CONFIG:Release>:-O3>)
    endif()
  else()
    rover_unity_library(rover_${module})
  endif()
  set_property(GLOBAL APPEND PROPERTY ROVER_ENGINE_MODULES rover_${module})
endfunction()

# TOML field reader: toml++ types in its interface, in-tree only.
add_library(rover_toml_fields INTERFACE)
target_include_directories(rover_toml_fields INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/internal)
target_link_libraries(rover_toml_fields INTERFACE tomlplusplus::tomlplusplus)

rover_engine_module(core ${ROVER_BUILDINFO_CPP})
add_dependencies(rover_core rover_buildinfo)
set_source_files_properties(${ROVER_BUILDINFO_CPP} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
# Provenance.hpp declares nlohmann::json through json_fwd.hpp: the include
# path is public, the full header is included only where JSON is built.
target_link_libraries(rover_core PUBLIC nlohmann_json::nlohmann_json
  PRIVATE $<BUILD_INTERFACE:rover_toml_fields> tomlplusplus::tomlplusplus)

rover_engine_module(terramechanics)
target_link_libraries(rover_terramechanics PUBLIC rover_core Eigen3::Eigen
  PRIVATE $<BUILD_INTERFACE:rover_toml_fields> tomlplusplus::tomlplusplus)

rover_engine_module(terrain)
target_link_libraries(rover_terrain PUBLIC rover_core Eigen3::Eigen)

rover_engine_module(multibody)
target_link_libraries(rover_multibody PUBLIC rover_core Eigen3::Eigen)

rover_engine_module(wheelsoil)
target_link_libraries(rover_wheelsoil PUBLIC rover_terramechanics rover_terrain rover_multibody)

rover_engine_module(rovers)
# The quasi-static solver (studies, optimize) also keeps -O3: at -O2 its tests
# execute 5 % more instructions (README, Build time) for 1.7 CPU s of compile.
if(ROVER_RELEASE_O2)
  set_source_files_properties(src/rovers/quasistatic/QuasiStaticRover.cpp
    PROPERTIES COMPILE_OPTIONS $<$<CONFIG:Release>:-O3>)
endif()
target_link_libraries(rover_rovers PUBLIC rover_wheelsoil
  PRIVATE $<BUILD_INTERFACE:rover_toml_fields> tomlplusplus::tomlplusplus)

add_library(engine INTERFACE)
add_library(rover::engine ALIAS engine)
target_link_libraries(engine INTERFACE rover_rovers)

# Command-line helpers of the tools (CLI11 in the interface), in-tree only.
add_library(rover_cli INTERFACE)
target_include_directories(rover_cli INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/internal)
target_link_libraries(rover_cli INTERFACE rover_core CLI11::CLI11)

# The linker's check of the layering: an executable per module that pulls in
# every object of the module's archive (whole-archive) and links nothing but
# the module's declared dependencies. A call into a module the layering does
# not allow is an undefined reference here, at build time.
get_property(_modules GLOBAL PROPERTY ROVER_ENGINE_MODULES)
set(_main ${CMAKE_CURRENT_BINARY_DIR}/layering_main.cpp)
file(CONFIGURE OUTPUT ${_main} CONTENT "int main() { return 0; }\n")
foreach(m ${_modules})
  add_executable(${m}_layering ${_main})
  set_target_properties(${m}_layering PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/layering)
  target_link_libraries(${m}_layering PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,${m}>")
endforeach()

rover_add_apps(engine)
