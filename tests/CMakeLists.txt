# GoogleTest suites, one executable per module (sources by glob: drop a
# *Test.cpp into the module's folder and re-run cmake), registered with CTest
# through gtest_discover_tests.
#
# Each engine suite links only its module's library (rover::multibody, ...),
# so a test needing another module says so here.
#
# Build time (issue 18): the suites are unity builds (ROVER_UNITY_TESTS, ON by
# default): CMake compiles them in batches of ROVER_UNITY_TESTS_BATCH files, so
# GoogleTest, Eigen and the engine headers are parsed once per batch instead of
# once per file. A test file's helpers live in an anonymous namespace (or are
# static) and may share a name with another file's only if they are the same
# entity; a file that cannot join a batch is listed in ROVER_UNITY_SKIP
# below. -DROVER_UNITY_TESTS=OFF compiles file by file (quicker rebuilds while
# editing one test).
option(ROVER_UNITY_TESTS "Compile the test suites as unity builds (batches)" ON)
set(ROVER_UNITY_TESTS_BATCH 8 CACHE STRING "Test files per unity batch")
# Files with a file-local helper of the same name and signature as one in
# another file of their batch (soilB(), kWheel, run(), ...) fail to compile
# with "redefinition of '{anonymous}::...'"; a file-scope using-directive
# leaks into the files after it (rovers/ has both rover::rovers::RoverDescription,
# planar, and rover::description::RoverDescription, 3-D). Such a file wraps
# its body (helpers, using-directives and tests) in a namespace named after
# it (e.g. `namespace regimes_test`), which keeps both to the file; a file
# listed here would compile on its own instead (none is, since every file
# that collided is wrapped).
set(ROVER_UNITY_SKIP)

# Build time (issue 18): in Release the suites' own code compiles at -O1. The
# libraries and executables they test keep their -O2/-O3. The 17 test units
# take 19 % less CPU at -O1 (327 -> 264 s, each compiled at both levels at
# once; README, Build time), and their own code (assertions, fixtures, small
# Eigen expressions) is a small part of a test's run time. No -ffast-math
# anywhere, so -O1 and -O2 compute the same doubles. -DROVER_TESTS_O1=OFF
# compiles them like the rest.
option(ROVER_TESTS_O1 "Release: compile the test suites' own code at -O1" ON)

set(ROVER_PCH_MIN_UNITS 8)
function(rover_add_test_suite name dir)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main GTest::gmock rover_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(${name} PRIVATE
    ROVER_SOURCE_DIR="${CMAKE_SOURCE_DIR}" ROVER_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  if(ROVER_TESTS_O1)
    target_compile_options(${name} PRIVATE $<$<CONFIG:Release>:-O1>)
  endif()
  set_target_properties(${name} PROPERTIES
    UNITY_BUILD ${ROVER_UNITY_TESTS} UNITY_BUILD_BATCH_SIZE ${ROVER_UNITY_TESTS_BATCH})
  set(batched 0)
  set(units 0)
  foreach(src ${sources})
    file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR} ${src})
    if(rel IN_LIST ROVER_UNITY_SKIP OR NOT ROVER_UNITY_TESTS)
      set_source_files_properties(${src} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
      math(EXPR units "${units} + 1")
    else()
      math(EXPR batched "${batched} + 1")
    endif()
  endforeach()
  math(EXPR units "${units} + (${batched} + ${ROVER_UNITY_TESTS_BATCH} - 1) / ${ROVER_UNITY_TESTS_BATCH}")
  # The suite's own precompiled header (cmake/RoverPch.cmake): GoogleTest and
  # Eigen parsed once per suite instead of once per compiled unit. Building it
  # costs 10-12 CPU s and it saves 1-2.5 s per unit, so only suites of
  # ROVER_PCH_MIN_UNITS compiled units or more get one (rovers_tests today).
  # (rover::core has no Eigen: its suite would get the standard headers only.)
  if(ROVER_PCH AND units GREATER_EQUAL ROVER_PCH_MIN_UNITS)
    if(name STREQUAL "core_tests")
      target_precompile_headers(${name} PRIVATE ${ROVER_PCH_STD_HEADERS} <gtest/gtest.h> <gmock/gmock.h>)
    else()
      target_precompile_headers(${name} PRIVATE ${ROVER_PCH_COMMON_HEADERS} <gtest/gtest.h> <gmock/gmock.h>)
    endif()
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES LABELS ${name})
endfunction()

rover_add_test_suite(core_tests core rover::core rover_cli)
rover_add_test_suite(terramechanics_tests terramechanics rover::terramechanics)
rover_add_test_suite(multibody_tests multibody rover::multibody rover::wheelsoil)
rover_add_test_suite(wheelsoil_tests wheelsoil rover::wheelsoil)
rover_add_test_suite(optimize_tests optimize optimize)
rover_add_test_suite(identify_tests identify identify)
rover_add_test_suite(rovers_tests rovers engine optimize)
# Issue 16: the 20-design quasi-static vs dynamic agreement (about a minute):
# its own executable, label rovers_long_tests (`ctest -L long` runs it, `-LE long` skips it).
rover_add_test_suite(rovers_long_tests rovers_long engine optimize)
if(TARGET rovers_long_tests)
  target_include_directories(rovers_long_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/rovers)
endif()
if(TARGET studies_framework)
  rover_add_test_suite(studies_tests studies studies_framework optimize)
endif()
# Issue 18: seeded mutation fuzzing of the file readers (in-process), and the
# table of bad inputs given to every tool and study (as child processes).
rover_add_test_suite(fuzz_tests fuzz engine optimize identify)
rover_add_test_suite(badinput_tests badinput engine)

# Suites that run the executables (through ROVER_BIN_DIR) need them built first.
if(TARGET terramechanics_tests)
  add_dependencies(terramechanics_tests single_wheel)
endif()
if(TARGET optimize_tests AND TARGET optimize_loads)
  add_dependencies(optimize_tests optimize_loads realize_loads)
endif()
if(TARGET identify_tests)
  add_dependencies(identify_tests identify_soil make_synthetic_experiments single_wheel sample_soils)
endif()
if(TARGET rovers_tests)
  add_dependencies(rovers_tests rover_describe rover_sim)
endif()
if(TARGET badinput_tests)
  add_dependencies(badinput_tests single_wheel optimize_loads identify_soil make_synthetic_experiments rover_describe rover_sim realize_loads sample_soils)
  # Every study executable, the index and studies_mpi (set by studies/).
  get_property(study_targets GLOBAL PROPERTY ROVER_STUDY_TARGETS)
  if(study_targets)
    add_dependencies(badinput_tests ${study_targets})
  endif()
endif()

# Issue 18: `cmake --install` into a scratch prefix, then a project outside
# the tree (tests/install: find_package(roverkit), one study source) built
# against it and run on the installed data. Label `install`; about one study
# compile and link.
add_test(NAME install.OutOfTreeStudy
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/install
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_test
    -DCXX=${CMAKE_CXX_COMPILER} "-DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install/InstallTest.cmake)
set_tests_properties(install.OutOfTreeStudy PROPERTIES LABELS install TIMEOUT 900)
