# identify: soil parameter identification from drawbar-pull/slip experiments
# with Ceres. One library, rover::identify.
file(GLOB_RECURSE IDENTIFY_SOURCES CONFIGURE_DEPENDS src/*.cpp)
if(NOT IDENTIFY_SOURCES)
  return()
endif()
add_library(identify ${IDENTIFY_SOURCES})
add_library(rover::identify ALIAS identify)
set_target_properties(identify PROPERTIES OUTPUT_NAME rover_identify)
rover_unity_library(identify)
target_include_directories(identify PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(identify PUBLIC engine Ceres::ceres PRIVATE Boost::headers $<BUILD_INTERFACE:rover_warnings>)

rover_add_apps(identify)
