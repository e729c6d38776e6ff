# rover_unity_library(<target>): compile a library of the project as a unity
# build (issue 18, build time). CMake concatenates its sources, in batches of
# ROVER_UNITY_LIBRARIES_BATCH files, into generated units
# (<build>/<dir>/CMakeFiles/<target>.dir/Unity/unity_<k>_cxx.cxx), so Eigen
# and the project headers are parsed, and the Eigen products, decompositions
# and dual-number kernels that every file of a module uses are instantiated
# and optimized, once per batch instead of once per file.
#
# What a library's source file may therefore not do: define a file-local
# helper (anonymous namespace or static) with the name of one in another file
# of its library unless it is the same entity (name it after its file:
# `SearchContext`, not `Context`), or define a macro. A namespace-scope
# using-directive in one file is seen by the files after it in the batch; the
# library files that have one (rover::description in the Chapter 4 study
# framework) all name the same namespace inside the same enclosing one. A
# unit with its own compile options (QuasiStaticRover.cpp at -O3) and the
# generated BuildInfo.cpp (it changes with every commit) compile alone.
#
# Which libraries: core, terrain and rovers of the engine, optimize, identify,
# the study framework and the predefined studies. The engine's stepping-path
# modules (terramechanics, multibody, wheelsoil; engine/CMakeLists.txt)
# compile file by file: in a batch GCC inlines differently (the 3x3 products
# of the constraint rows become calls) and rover_sim executes 1.1 % more
# instructions.
#
# Same compiler, flags and code, so the results are the same: with unity on
# and off rover_sim writes a byte-identical history.csv (README, Build time).
# -DROVER_UNITY_LIBRARIES=OFF compiles file by file (quicker rebuilds while
# editing one file of a large module).
option(ROVER_UNITY_LIBRARIES "Compile the project's libraries as unity builds (batches of files)" ON)
set(ROVER_UNITY_LIBRARIES_BATCH 8 CACHE STRING "Library source files per unity batch")

function(rover_unity_library target)
  set_target_properties(${target} PROPERTIES
    UNITY_BUILD ${ROVER_UNITY_LIBRARIES} UNITY_BUILD_BATCH_SIZE ${ROVER_UNITY_LIBRARIES_BATCH})
endfunction()
