#pragma once

#include <pybind11/pybind11.h>

/// Fills the submodule cogbaxter._core.vision (camera model, renderer, detector).
void register_vision(pybind11::module_& m);
