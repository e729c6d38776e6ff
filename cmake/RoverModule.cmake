# rover_add_apps(<library>): every <module>/apps/<tool>.cpp becomes the
# executable <tool> (in bin/), linked to the module's library and CLI11
# (rover_cli: rover/core/CommandLine.hpp).
# Adding a tool to a module = one source file; re-run cmake.
function(rover_add_apps library)
  file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/*.cpp)
  foreach(app_src ${app_sources})
    get_filename_component(app ${app_src} NAME_WE)
    add_executable(${app} ${app_src})
    set_property(GLOBAL APPEND PROPERTY ROVER_TOOLS ${app})
    target_link_libraries(${app} PRIVATE ${library} rover_cli rover_warnings)
    # Tools find shipped data by name (a soil "A" is data/soils/A.toml).
    target_compile_definitions(${app} PRIVATE ROVER_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
  endforeach()
endfunction()
