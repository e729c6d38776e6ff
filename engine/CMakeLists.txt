# engine: core conventions (errors, files, CSV), terramechanics (wheel-soil
# models) and multibody dynamics. One library, rover::engine.
file(GLOB_RECURSE ENGINE_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_library(engine ${ENGINE_SOURCES} ${ROVER_BUILDINFO_CPP})
add_library(rover::engine ALIAS engine)
add_dependencies(engine rover_buildinfo)
target_include_directories(engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(engine
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE tomlplusplus::tomlplusplus rover_warnings)
# No errno from libm: lets GCC fuse sin/cos into sincos and vectorize.
target_compile_options(engine PRIVATE -fno-math-errno)

rover_add_apps(engine)
