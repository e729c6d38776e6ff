# Google Benchmark executables (built into bin/ like every executable).
add_executable(terramechanics_bench terramechanics_bench.cpp)
target_link_libraries(terramechanics_bench PRIVATE engine benchmark::benchmark rover_warnings)
target_compile_definitions(terramechanics_bench PRIVATE ROVER_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
