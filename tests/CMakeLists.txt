# GoogleTest suites, one executable per module (sources by glob: drop a
# *Test.cpp into the module's folder and re-run cmake), registered with CTest
# through gtest_discover_tests.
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
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES LABELS ${name})
endfunction()

rover_add_test_suite(core_tests core engine)
rover_add_test_suite(terramechanics_tests terramechanics engine)
rover_add_test_suite(multibody_tests multibody engine)
rover_add_test_suite(wheelsoil_tests wheelsoil engine)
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
  add_dependencies(optimize_tests optimize_loads)
endif()
if(TARGET identify_tests)
  add_dependencies(identify_tests identify_soil make_synthetic_experiments single_wheel)
endif()
if(TARGET rovers_tests)
  add_dependencies(rovers_tests rover_describe rover_sim)
endif()
if(TARGET badinput_tests)
  add_dependencies(badinput_tests single_wheel optimize_loads identify_soil make_synthetic_experiments rover_describe)
  # Every study executable, the index and studies_mpi (set by studies/).
  get_property(study_targets GLOBAL PROPERTY ROVER_STUDY_TARGETS)
  if(study_targets)
    add_dependencies(badinput_tests ${study_targets})
  endif()
endif()
