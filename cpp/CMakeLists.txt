# The compiled core. Each module folder builds a static library `cogbaxter_<module>` (its C++
# API, which the gtests link) and one binding file `<module>_py.cc` that adapts that API to
# Python. All bindings are linked into a single private extension, `cogbaxter._core`, with one
# submodule per C++ module; the public Python modules (cogbaxter.kinematics, ...) wrap it.

# Headers shared by the bindings: the numpy boundary checks and the project's error types.
add_library(cogbaxter_common INTERFACE)
target_include_directories(cogbaxter_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cogbaxter_common INTERFACE Eigen3::Eigen)

add_subdirectory(kinematics)
add_subdirectory(spatial)
add_subdirectory(vision)

# No link-time optimisation: the hot code lives in the static module libraries, which LTO of
# the binding layer does not reach, and LTO would cost every rebuild ~20 s of linking.
pybind11_add_module(_core MODULE NO_EXTRAS core_py.cc)
target_sources(_core PRIVATE kinematics/kinematics_py.cc spatial/spatial_py.cc vision/vision_py.cc)
target_link_libraries(_core PRIVATE cogbaxter_common cogbaxter::warnings)
target_link_libraries(_core PRIVATE cogbaxter_kinematics cogbaxter_spatial cogbaxter_vision)
install(TARGETS _core LIBRARY DESTINATION cogbaxter)

# Typing stubs of the extension, one .pyi per submodule, generated from the module just built
# (pybind11-stubgen imports it) and installed beside it as cogbaxter/_core/*.pyi. Off in the
# sanitizer build, whose extension cannot be imported by an uninstrumented interpreter.
option(COGBAXTER_STUBS "Generate typing stubs of cogbaxter._core (needs pybind11-stubgen)"
       ${COGBAXTER_STUBS_DEFAULT})
if(COGBAXTER_STUBS)
  set(_cogbaxter_stubs ${CMAKE_CURRENT_BINARY_DIR}/stubs)
  add_custom_command(TARGET _core POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${_cogbaxter_stubs}
    COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/stubgen.py
            $<TARGET_FILE:_core> ${PROJECT_SOURCE_DIR}/python ${_cogbaxter_stubs}
    COMMENT "Typing stubs of cogbaxter._core (pybind11-stubgen)"
    VERBATIM)
  install(DIRECTORY ${_cogbaxter_stubs}/cogbaxter/_core DESTINATION cogbaxter)
endif()
