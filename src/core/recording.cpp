#include "mova/core/recording.hpp"

#include <utility>

#include "mova/core/error.hpp"

namespace mova {

const ImuSamples& Recording::imu(std::size_t i) const {
  if (i >= imus.size()) {
    throw Error("the recording '" + provenance.source + "' has " + std::to_string(imus.size()) +
                " IMU(s), sensor " + std::to_string(i + 1) +
                " was asked for. Fix: for two sensors name the columns acc1_…, gyr1_…, acc2_…, "
                "gyr2_…");
  }
  return imus[i];
}

ImuSamples& Recording::imu(std::size_t i) {
  return const_cast<ImuSamples&>(std::as_const(*this).imu(i));
}

const ExtraColumn* Recording::find_extra(std::string_view name) const {
  for (const auto& column : extra) {
    if (column.name == name) return &column;
  }
  return nullptr;
}

double Recording::duration_s() const { return size() < 2 ? 0.0 : t_s(size() - 1) - t_s(0); }

}  // namespace mova
