# `cmake --install <build> --prefix <dir>` (issue 18): the libraries, their
# public headers, the tools and studies, the shipped data and the CMake
# package `roverkit`, so a project outside the tree can
#
#   find_package(roverkit 0.1 REQUIRED)   # CMAKE_PREFIX_PATH=<dir>
#   add_executable(my_study my_study.cpp)
#   target_link_libraries(my_study PRIVATE rover::studies_main)
#
# (tests/install builds such a study from an installed tree). Targets keep
# their in-tree names: rover::core, rover::terramechanics, rover::terrain,
# rover::multibody, rover::wheelsoil, rover::rovers, rover::engine (all six),
# rover::optimize, rover::identify, rover::studies, rover::studies_main.
# Not installed: rover/core/TomlFields.hpp and rover/core/CommandLine.hpp
# (engine/internal: toml++ and CLI11 types in their interfaces), tests,
# benchmarks, the example studies.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(ROVER_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/roverkit)
set(ROVER_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/roverkit/data)

get_property(_modules GLOBAL PROPERTY ROVER_ENGINE_MODULES)
set(_libraries ${_modules} engine)
foreach(t optimize identify studies_framework studies_main)
  if(TARGET ${t})
    list(APPEND _libraries ${t})
  endif()
endforeach()
install(TARGETS ${_libraries} EXPORT roverkitTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

get_property(_tools GLOBAL PROPERTY ROVER_TOOLS)
get_property(_studies GLOBAL PROPERTY ROVER_INSTALLED_STUDIES)
install(TARGETS ${_tools} ${_studies} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# bin/<study>: a symbolic link to the multi-call `studies` (studies/CMakeLists.txt).
get_property(_study_links GLOBAL PROPERTY ROVER_STUDY_LINKS)
foreach(name ${_study_links})
  install(CODE "file(CREATE_LINK studies \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}/${name}\" SYMBOLIC)")
endforeach()

foreach(dir engine/include optimize/include identify/include studies/framework/include)
  if(EXISTS ${CMAKE_SOURCE_DIR}/${dir})
    install(DIRECTORY ${CMAKE_SOURCE_DIR}/${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
      FILES_MATCHING PATTERN "*.hpp")
  endif()
endforeach()
install(DIRECTORY ${CMAKE_SOURCE_DIR}/data/ DESTINATION ${ROVER_INSTALL_DATADIR})

install(EXPORT roverkitTargets NAMESPACE rover:: DESTINATION ${ROVER_INSTALL_CMAKEDIR})
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/package/roverkitConfig.cmake.in
  ${CMAKE_BINARY_DIR}/package/roverkitConfig.cmake
  INSTALL_DESTINATION ${ROVER_INSTALL_CMAKEDIR}
  PATH_VARS ROVER_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/package/roverkitConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/package/roverkitConfig.cmake
  ${CMAKE_BINARY_DIR}/package/roverkitConfigVersion.cmake
  DESTINATION ${ROVER_INSTALL_CMAKEDIR})
