// The double instantiation of the orientation EKF; Jets are instantiated where they are used.

#include "mova/orientation/ekf.hpp"

namespace mova {

template class OrientationEkf<double>;

}  // namespace mova
