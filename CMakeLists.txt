# cogbaxter: the C++ performance core (kinematics, vision, spatial) and its Python extension.
# Built by scikit-build-core from pyproject.toml; a plain `cmake -S . -B build` works too.
cmake_minimum_required(VERSION 3.20...4.5)
project(cogbaxter LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# The C++ tests are built when cogbaxter is the top-level project (development);
# wheels switch them off in pyproject.toml.
option(COGBAXTER_BUILD_TESTS "Build the gtest suite under tests/cpp" ${PROJECT_IS_TOP_LEVEL})

include(cpp/cmake/dependencies.cmake)

add_subdirectory(cpp)

if(COGBAXTER_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests/cpp)
  add_subdirectory(bench)
endif()
