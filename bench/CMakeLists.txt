# Google Benchmark executables (built into bin/ like every executable).
# rover_add_bench(<name> <library>) builds bench/<name>.cpp against
# the module library it measures; ROVER_SOURCE_DIR lets it read data/.
function(rover_add_bench name library)
  if(NOT TARGET ${library})
    return()
  endif()
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${library} benchmark::benchmark rover_warnings)
  target_compile_definitions(${name} PRIVATE ROVER_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  # The test command builds the benchmarks too (they must compile in CI) but
  # does not time them: this smoke test only checks that the executable
  # starts and registers its benchmarks (label `bench`, well under a second).
  if(ROVER_BUILD_TESTS)
    add_test(NAME bench.${name}.Registers COMMAND ${name} --benchmark_list_tests=true)
    set_tests_properties(bench.${name}.Registers PROPERTIES LABELS bench PASS_REGULAR_EXPRESSION "BM_")
  endif()
endfunction()

rover_add_bench(terramechanics_bench engine)  # issue 3: force evaluations and quasi-static solves
rover_add_bench(engine_bench engine)          # issue 4: one step of chains and of the rover-like tree
rover_add_bench(wheelsoil_bench engine)       # issue 6: dynamic test bed and six-wheel body steps
rover_add_bench(sweep_bench optimize)         # issue 5: thread speed-up and overhead per point
rover_add_bench(loads_bench optimize)         # issue 7: Ipopt, NLopt, KKT, model-based curves
rover_add_bench(chapter3_bench optimize)      # issue 9: predictive and observative planar rover, NLopt drivers
rover_add_bench(identify_bench identify)      # issue 8: 15- and 1,000-point fits
rover_add_bench(quasistatic_bench engine)     # issue 16: quasi-static RCP steady state vs the dynamic run

# Optional comparison with MuJoCo (issue 13): built only when its header and
# library are found (Debian: apt-get install libmujoco-dev), skipped otherwise.
find_path(ROVER_MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(ROVER_MUJOCO_LIBRARY mujoco)
if(ROVER_MUJOCO_INCLUDE_DIR AND ROVER_MUJOCO_LIBRARY AND TARGET engine)
  message(STATUS "MuJoCo found (${ROVER_MUJOCO_LIBRARY}): building mujoco_compare_bench")
  rover_add_bench(mujoco_compare_bench engine)
  target_include_directories(mujoco_compare_bench SYSTEM PRIVATE ${ROVER_MUJOCO_INCLUDE_DIR})
  target_link_libraries(mujoco_compare_bench PRIVATE ${ROVER_MUJOCO_LIBRARY})
else()
  message(STATUS "MuJoCo not found: mujoco_compare_bench skipped (apt-get install libmujoco-dev)")
endif()
