#pragma once
// The Ceres Jets OrientationEkf is instantiated for in src/orientation/ekf.cpp: the scalar the
// Jet test of Paper I's likelihood (tests/orientation/ekf_jet_test.cpp) differentiates with, two
// parameters (an accelerometer scale and offset). Not installed: Ceres is a private dependency.
// Differentiating through the filter with another Jet adds its line here and in ekf.cpp.

#include <ceres/jet.h>

#include "mova/orientation/ekf.hpp"

namespace mova::orientation {

extern template class OrientationEkf<ceres::Jet<double, 2>>;

}  // namespace mova::orientation
