# Google Benchmark executables (built into bin/ like every executable).
add_executable(terramechanics_bench terramechanics_bench.cpp)
target_link_libraries(terramechanics_bench PRIVATE engine benchmark::benchmark rover_warnings)
target_compile_definitions(terramechanics_bench PRIVATE ROVER_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# Sweep engine (issue 5): thread speed-up and framework overhead per point.
if(TARGET optimize)
  add_executable(sweep_bench sweep_bench.cpp)
  target_link_libraries(sweep_bench PRIVATE optimize benchmark::benchmark rover_warnings)
  target_compile_definitions(sweep_bench PRIVATE ROVER_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()

# Soil identification (issue 8): 15- and 1,000-point fits.
if(TARGET identify)
  add_executable(identify_bench identify_bench.cpp)
  target_link_libraries(identify_bench PRIVATE identify benchmark::benchmark rover_warnings)
  target_compile_definitions(identify_bench PRIVATE ROVER_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()

# Multibody engine (issue 4): cost of one step, chains and the rover-like tree.
add_executable(engine_bench engine_bench.cpp)
target_link_libraries(engine_bench PRIVATE engine benchmark::benchmark rover_warnings)

# Wheel-soil coupling (issue 6): one step of the dynamic test bed and of a six-wheel body.
add_executable(wheelsoil_bench wheelsoil_bench.cpp)
target_link_libraries(wheelsoil_bench PRIVATE engine benchmark::benchmark rover_warnings)
target_compile_definitions(wheelsoil_bench PRIVATE ROVER_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# Multipass load optimization (issue 7): Ipopt, NLopt, KKT and the model-based curves.
if(TARGET optimize)
  add_executable(loads_bench loads_bench.cpp)
  target_link_libraries(loads_bench PRIVATE optimize benchmark::benchmark rover_warnings)
  target_compile_definitions(loads_bench PRIVATE ROVER_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()

# Chapter 3 (issue 9): one predictive planar-rover simulation, one drawbar-pull run, observative reactions, NLopt drivers.
if(TARGET optimize)
  add_executable(chapter3_bench chapter3_bench.cpp)
  target_link_libraries(chapter3_bench PRIVATE optimize benchmark::benchmark rover_warnings)
  target_compile_definitions(chapter3_bench PRIVATE ROVER_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()
