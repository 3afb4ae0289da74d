# The compiled core. Each module folder builds a static library `cogbaxter_<module>` (its C++
# API, which the gtests link) and one binding file `<module>_py.cc` that adapts that API to
# Python. All bindings are linked into a single private extension, `cogbaxter._core`, with one
# submodule per C++ module; the public Python modules (cogbaxter.kinematics, ...) wrap it.

# Headers shared by the bindings: the numpy boundary checks and the project's error types.
add_library(cogbaxter_common INTERFACE)
target_include_directories(cogbaxter_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cogbaxter_common INTERFACE Eigen3::Eigen)

add_subdirectory(vision)

pybind11_add_module(_core MODULE core_py.cc)
target_sources(_core PRIVATE vision/vision_py.cc)
target_link_libraries(_core PRIVATE cogbaxter_common cogbaxter::warnings)
target_link_libraries(_core PRIVATE cogbaxter_vision)
install(TARGETS _core LIBRARY DESTINATION cogbaxter)
