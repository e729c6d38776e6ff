# identify: soil parameter identification from drawbar-pull/slip experiments
# with Ceres. One library, rover::identify.
file(GLOB_RECURSE IDENTIFY_SOURCES CONFIGURE_DEPENDS src/*.cpp)
if(NOT IDENTIFY_SOURCES)
  return()
endif()
add_library(identify ${IDENTIFY_SOURCES})
add_library(rover::identify ALIAS identify)
target_include_directories(identify PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(identify PUBLIC engine Ceres::ceres PRIVATE rover_warnings)

file(GLOB IDENTIFY_APPS CONFIGURE_DEPENDS apps/*.cpp)
foreach(app_src ${IDENTIFY_APPS})
  get_filename_component(app ${app_src} NAME_WE)
  add_executable(${app} ${app_src})
  target_link_libraries(${app} PRIVATE identify CLI11::CLI11 rover_warnings)
endforeach()
