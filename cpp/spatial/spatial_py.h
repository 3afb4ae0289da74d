#pragma once
// Binds cpp/spatial (the Bullet scene) into cogbaxter._core.spatial.

#include <pybind11/pybind11.h>

// Takes the submodule by value (a handle) so that core_py.cc can pass def_submodule()'s result.
void register_spatial(pybind11::module_ m);
