#pragma once

#include <pybind11/pybind11.h>

/// Fills cogbaxter._core.kinematics (wrapped by the public cogbaxter.kinematics).
void register_kinematics(pybind11::module_ m);  // by value: def_submodule returns a temporary
