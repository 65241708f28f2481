// The orientation EKF's instantiations: double (the library's filter) and the Ceres Jets of
// ekf_jet.hpp (Paper I's likelihood differentiated through the filter).

#include "ekf_impl.hpp"
#include "ekf_jet.hpp"

namespace mova::orientation {

template class OrientationEkf<double>;
template class OrientationEkf<ceres::Jet<double, 2>>;

}  // namespace mova::orientation
