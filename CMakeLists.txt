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

# AddressSanitizer and UndefinedBehaviorSanitizer for the project's own code: the C++ tests and
# the extension (third-party libraries stay uninstrumented). Use a separate build tree;
# `scripts/fuzz --sanitize` configures build/sanitize with it and runs the tests and the fuzz
# targets there, preloading the sanitizer runtime into the (uninstrumented) interpreter.
option(COGBAXTER_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(COGBAXTER_SANITIZE)
  # Every undefined behaviour aborts (no recovery), so that a fuzz run reports it as a crash.
  # -O1 -g1 (line tables): the usual level for sanitizers, and Eigen-heavy files compile
  # several times faster than at -O2 -g.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -O1 -g1)
  add_link_options(-fsanitize=address,undefined)
endif()
if(COGBAXTER_SANITIZE)
  set(COGBAXTER_STUBS_DEFAULT OFF)
else()
  set(COGBAXTER_STUBS_DEFAULT ON)
endif()

include(cpp/cmake/dependencies.cmake)

add_subdirectory(cpp)

if(COGBAXTER_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests/cpp)
  add_subdirectory(bench)
endif()
