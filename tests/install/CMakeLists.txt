# A project outside the source tree, built against an installed roverkit
# (issue 18): tests/install/InstallTest.cmake installs the build tree into a
# scratch prefix, configures this directory with CMAKE_PREFIX_PATH=<prefix>,
# builds it and runs the study. It is also the smallest template of a study of
# one's own.
cmake_minimum_required(VERSION 3.25)
project(installed_study LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(roverkit 0.1 REQUIRED)

# A study = one source file with ROVER_STUDY(...); main() comes from rover::studies_main.
add_executable(installed_sinkage installed_sinkage.cpp)
target_link_libraries(installed_sinkage PRIVATE rover::studies_main)
