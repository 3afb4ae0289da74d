# Every third-party dependency of the C++ core is located here, once, and exposed as an
# imported target named cogbaxter::<name>. Debian 12's packages are the reference platform.
#
# Why not the packages' own CMake config files: Bullet's has relative paths and needs the
# -extras package, orocos_kdl's exports a bare library name, and Debian's slim OpenCV -dev
# packages ship no OpenCVConfig.cmake at all (that comes only with libopencv-dev, ~690 MB).
# pkg-config files are correct for Bullet, KDL and urdfdom, and OpenCV is found by path.

find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Python 3.11 COMPONENTS Interpreter Development.Module REQUIRED)
# 3.0 for py::native_enum: C++ enums bound as Python enum.IntEnum.
find_package(pybind11 3.0 CONFIG REQUIRED)

pkg_check_modules(COGBAXTER_KDL REQUIRED IMPORTED_TARGET orocos-kdl)
pkg_check_modules(COGBAXTER_URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
pkg_check_modules(COGBAXTER_BULLET REQUIRED IMPORTED_TARGET bullet)
add_library(cogbaxter::kdl ALIAS PkgConfig::COGBAXTER_KDL)
add_library(cogbaxter::urdfdom ALIAS PkgConfig::COGBAXTER_URDFDOM)
# urdfdom's public header includes tinyxml.h, but urdfdom.pc does not list TinyXML.
pkg_check_modules(COGBAXTER_TINYXML REQUIRED IMPORTED_TARGET tinyxml)
target_link_libraries(PkgConfig::COGBAXTER_URDFDOM INTERFACE PkgConfig::COGBAXTER_TINYXML)
add_library(cogbaxter::bullet ALIAS PkgConfig::COGBAXTER_BULLET)

find_path(COGBAXTER_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
set(_cogbaxter_opencv_libs)
foreach(_module core imgproc)
  find_library(COGBAXTER_OPENCV_${_module} opencv_${_module} REQUIRED)
  list(APPEND _cogbaxter_opencv_libs ${COGBAXTER_OPENCV_${_module}})
endforeach()
add_library(cogbaxter_opencv INTERFACE)
target_include_directories(cogbaxter_opencv SYSTEM INTERFACE ${COGBAXTER_OPENCV_INCLUDE_DIR})
target_link_libraries(cogbaxter_opencv INTERFACE ${_cogbaxter_opencv_libs})
add_library(cogbaxter::opencv ALIAS cogbaxter_opencv)

if(COGBAXTER_BUILD_TESTS)
  find_package(GTest 1.10 REQUIRED)
endif()

# Warnings for the project's own targets only.
add_library(cogbaxter_warnings INTERFACE)
target_compile_options(cogbaxter_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
add_library(cogbaxter::warnings ALIAS cogbaxter_warnings)
