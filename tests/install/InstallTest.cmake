# ctest `install.OutOfTreeStudy` (tests/CMakeLists.txt):
#   cmake -DBUILD_DIR=<build tree> -DSOURCE_DIR=<tests/install> -DWORK_DIR=<scratch>
#         [-DCXX=<compiler>] [-DLAUNCHER=<ccache>] -P InstallTest.cmake
# 1. cmake --install the build tree into WORK_DIR/prefix;
# 2. configure and build tests/install (find_package(roverkit)) in WORK_DIR/build;
# 3. run its study on the installed data and check the results: columns,
#    one row per load, the equilibrium F_n(z) = W to 1e-6 W, and sinkage
#    growing with the load.
foreach(v BUILD_DIR SOURCE_DIR WORK_DIR)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "InstallTest.cmake: -D${v}=... missing")
  endif()
endforeach()
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
endfunction()

run("install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(f lib/cmake/roverkit/roverkitConfig.cmake include/rover/studies/Study.hpp
          include/rover/multibody/MultibodySystem.hpp share/roverkit/data/soils/A.toml bin/studies bin/kphi_effect
          bin/single_wheel)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()
# The internal headers carry toml++ and CLI11 types: not part of the package.
foreach(f include/rover/core/TomlFields.hpp include/rover/core/CommandLine.hpp)
  if(EXISTS ${prefix}/${f})
    message(FATAL_ERROR "installed although internal: ${f}")
  endif()
endforeach()

set(same_compiler)
if(CXX)
  list(APPEND same_compiler -DCMAKE_CXX_COMPILER=${CXX})
endif()
if(LAUNCHER)
  list(APPEND same_compiler -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER})
endif()
run("configure" ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR}/build -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_PREFIX_PATH=${prefix} ${same_compiler})
run("build" ${CMAKE_COMMAND} --build ${WORK_DIR}/build)

set(ENV{ROVER_DATA_DIR} ${prefix}/share/roverkit/data)
run("study" ${WORK_DIR}/build/installed_sinkage --out ${WORK_DIR}/out --quiet --set loads=50,100,200,400)
# CMake has no floating point: awk (Debian's required mawk) checks the numbers.
find_program(AWK awk REQUIRED)
set(check [=[
NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i; next }
{
  W = $col["load_N"]; z = $col["sinkage_m"]; Fn = $col["normal_force_N"]; ++rows
  d = Fn - W; if (d < 0) d = -d
  if (d > 1e-6 * W) { printf "load %s N: F_n(z) = %s N, not the load\n", W, Fn; bad = 1 }
  if (!(z > 0) || z <= last) { printf "load %s N: sinkage %s m does not grow with the load\n", W, z; bad = 1 }
  last = z
}
END {
  if (!("load_N" in col) || !("sinkage_m" in col) || !("normal_force_N" in col)) { print "missing columns"; bad = 1 }
  if (rows != 4) { printf "%d rows, expected 4\n", rows; bad = 1 }
  exit bad
}
]=])
file(WRITE ${WORK_DIR}/check.awk "${check}")  # a file: the program has semicolons
execute_process(COMMAND ${AWK} -F, -f ${WORK_DIR}/check.awk ${WORK_DIR}/out/results.csv
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "results.csv of the installed study:\n${out}${err}")
endif()
message(STATUS "installed roverkit: out-of-tree study built and checked")
file(REMOVE_RECURSE ${WORK_DIR})
