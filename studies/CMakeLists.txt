# studies: the study framework (framework/) and the predefined studies.
#
# Adding a study = one source file: studies/<name>.cpp becomes the study
# <name>, run as bin/<name>; studies/examples/<name>.cpp becomes the executable
# <name> (examples and test studies, not listed). Re-run cmake after adding a
# file. Each study's object file registers the study (ROVER_STUDY).
#
# The predefined studies are one object library compiled as unity batches
# (rover_unity_library, cmake/RoverUnity.cmake): eight study files parse the
# framework, Eigen and nlohmann-json once and share their instantiations (the
# first eight: 45 CPU s as eight units, 18 s as one batch). So they are linked
# once, into the multi-call executable `studies` (framework/main/IndexMain.cpp),
# and bin/<name> is a symbolic link to it: run under a study's name, `studies`
# runs that study (`studies <name> ...` does the same). Each study file keeps
# its helpers in a namespace named after it (`namespace kphi_effect_study`).
# An example or a user's own study (find_package(roverkit), rover::studies_main)
# is an executable of its own that holds exactly one study.
if(NOT TARGET optimize)
  return()
endif()

file(GLOB STUDIES_FRAMEWORK_SOURCES CONFIGURE_DEPENDS framework/src/*.cpp)
add_library(studies_framework STATIC ${STUDIES_FRAMEWORK_SOURCES})
add_library(rover::studies ALIAS studies_framework)
rover_unity_library(studies_framework)
target_include_directories(studies_framework PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/framework/include> $<INSTALL_INTERFACE:include>)
set_target_properties(studies_framework PROPERTIES EXPORT_NAME studies OUTPUT_NAME rover_studies)
target_link_libraries(studies_framework
  PUBLIC optimize engine nlohmann_json::nlohmann_json
  PRIVATE $<BUILD_INTERFACE:rover_cli> CLI11::CLI11 tomlplusplus::tomlplusplus $<BUILD_INTERFACE:rover_warnings>)
target_include_directories(studies_framework SYSTEM PRIVATE ${ROVER_MUSTACHE_INCLUDE})
target_compile_definitions(studies_framework PRIVATE
  ROVER_DATA_DIR="${CMAKE_SOURCE_DIR}/data"
  ROVER_STUDIES_HAVE_MPI=$<BOOL:${ROVER_HAVE_MPI}>)

add_library(studies_main STATIC framework/main/StudyMain.cpp)
target_link_libraries(studies_main PUBLIC studies_framework PRIVATE $<BUILD_INTERFACE:rover_warnings>)
set_target_properties(studies_main PROPERTIES EXPORT_NAME studies_main OUTPUT_NAME rover_studies_main)

# Their precompiled header (cmake/RoverPch.cmake), built once, reused by the
# predefined studies' batches and the examples.
rover_pch_target(rover_pch_studies HEADERS <nlohmann/json.hpp> <rover/core/Error.hpp> <rover/studies/Study.hpp>
  LINK studies_framework rover_warnings)

file(GLOB ROVER_STUDY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
file(GLOB ROVER_EXAMPLE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/examples/*.cpp)
set(ROVER_PREDEFINED_STUDIES)
foreach(src ${ROVER_STUDY_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  list(APPEND ROVER_PREDEFINED_STUDIES ${name})
endforeach()

add_library(studies_predefined OBJECT ${ROVER_STUDY_SOURCES})
# uncertain_design uses the soil identification (identify/, Ceres).
target_link_libraries(studies_predefined PUBLIC studies_framework identify PRIVATE rover_warnings)
rover_unity_library(studies_predefined)
rover_pch_reuse(studies_predefined rover_pch_studies)

# `studies`: every predefined study, and their index; bin/<study> links to it.
add_executable(studies framework/main/IndexMain.cpp)
target_link_libraries(studies PRIVATE studies_predefined studies_framework rover_warnings)
set(_links)
foreach(name ${ROVER_PREDEFINED_STUDIES})
  list(APPEND _links COMMAND ${CMAKE_COMMAND} -E create_symlink studies ${name})
endforeach()
add_custom_command(TARGET studies POST_BUILD ${_links}
  WORKING_DIRECTORY ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} VERBATIM)

# An example is an executable of its own (one study, main() from studies_main).
set(ROVER_EXAMPLE_STUDIES)
foreach(src ${ROVER_EXAMPLE_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_library(study_${name} OBJECT ${src})
  target_link_libraries(study_${name} PUBLIC studies_framework PRIVATE rover_warnings)
  rover_pch_reuse(study_${name} rover_pch_studies)
  add_executable(${name} $<TARGET_OBJECTS:study_${name}>)
  target_link_libraries(${name} PRIVATE studies_main studies_framework)
  list(APPEND ROVER_EXAMPLE_STUDIES ${name})
endforeach()

# `chapter4_table [results]`: the README's "Chapter 4 reproduced" table from
# every results/<study>/thesis_comparison.csv (scripts/update_chapter4_table.sh).
add_executable(chapter4_table framework/main/Chapter4TableMain.cpp)
target_link_libraries(chapter4_table PRIVATE studies_framework rover_warnings)

# `studies_mpi <study> ...`: any study over MPI ranks (Open MPI, optional).
set(ROVER_STUDY_TARGETS studies chapter4_table ${ROVER_EXAMPLE_STUDIES})
if(ROVER_HAVE_MPI)
  add_executable(studies_mpi framework/main/MpiMain.cpp)
  target_link_libraries(studies_mpi PRIVATE studies_predefined studies_framework MPI::MPI_CXX rover_warnings)
  foreach(name ${ROVER_EXAMPLE_STUDIES})
    target_link_libraries(studies_mpi PRIVATE study_${name})
  endforeach()
  list(APPEND ROVER_STUDY_TARGETS studies_mpi)
endif()

# The studies test suite (tests/studies, defined after this directory) runs
# these executables: build them with it.
set_property(GLOBAL PROPERTY ROVER_STUDY_TARGETS ${ROVER_STUDY_TARGETS})
# Installed (cmake/RoverInstall.cmake): `studies` with a link per predefined
# study, studies_mpi.
set(_installed studies)
if(ROVER_HAVE_MPI)
  list(APPEND _installed studies_mpi)
endif()
set_property(GLOBAL PROPERTY ROVER_INSTALLED_STUDIES ${_installed})
set_property(GLOBAL PROPERTY ROVER_STUDY_LINKS ${ROVER_PREDEFINED_STUDIES})
function(rover_studies_test_dependencies)
  get_property(targets GLOBAL PROPERTY ROVER_STUDY_TARGETS)
  if(TARGET studies_tests)
    add_dependencies(studies_tests ${targets})
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${CMAKE_SOURCE_DIR} CALL rover_studies_test_dependencies)
