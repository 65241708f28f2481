// Uses the installed mova package: builds a recording and prints what the library reports.
#include <iostream>

#include "mova/core/recording.hpp"
#include "mova/version.hpp"

int main() {
  mova::Recording rec;
  rec.t_s = Eigen::VectorXd::LinSpaced(101, 0.0, 1.0);
  std::cout << "mova " << mova::kVersion << ": " << rec.size() << " samples over "
            << rec.duration_s() << " s\n";
  return rec.duration_s() == 1.0 ? 0 : 1;
}
