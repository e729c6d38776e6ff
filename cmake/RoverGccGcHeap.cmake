# Build time (issue 18): GCC spends 5-7 % of a unit's CPU in its garbage
# collector (-ftime-report, "garbage collection"), which by default first runs
# at a heap of 128 MiB (`ggc-min-heapsize`). A larger threshold skips most
# collections (about 3.5 % of the non-test compile CPU, README Build time);
# the object files are byte-identical, the price is memory (peak
# 1.46 -> 1.83 GiB for the largest test unit). The threshold is a quarter of
# the memory per logical core (the machine's, or a container's cgroup limit
# when lower), between GCC's 128 MiB and 1 GiB, so a parallel build on many
# cores with little memory keeps GCC's default.
# -DROVER_GCC_GC_HEAP=OFF leaves GCC's default everywhere.
option(ROVER_GCC_GC_HEAP "GCC: collect garbage later (faster compiles, more memory)" ON)
if(ROVER_GCC_GC_HEAP AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  cmake_host_system_information(RESULT rover_mem_mib QUERY TOTAL_PHYSICAL_MEMORY)
  cmake_host_system_information(RESULT rover_cores QUERY NUMBER_OF_LOGICAL_CORES)
  foreach(limit_file /sys/fs/cgroup/memory.max /sys/fs/cgroup/memory/memory.limit_in_bytes)
    if(EXISTS ${limit_file})
      file(STRINGS ${limit_file} rover_limit LIMIT_COUNT 1)
      string(LENGTH "${rover_limit}" rover_limit_digits)
      # "max", or cgroup v1's near-2^63 "no limit": not a limit (and too large for math()).
      if(rover_limit MATCHES "^[0-9]+$" AND rover_limit_digits LESS 16)
        math(EXPR rover_limit_mib "${rover_limit} / 1048576")
        if(rover_limit_mib LESS rover_mem_mib)
          set(rover_mem_mib ${rover_limit_mib})
        endif()
      endif()
    endif()
  endforeach()
  math(EXPR rover_gc_heap_kib "${rover_mem_mib} * 1024 / (4 * ${rover_cores})")
  if(rover_gc_heap_kib GREATER 1048576)
    set(rover_gc_heap_kib 1048576)
  endif()
  if(rover_gc_heap_kib GREATER 131072)
    add_compile_options(--param=ggc-min-heapsize=${rover_gc_heap_kib})
  endif()
endif()
