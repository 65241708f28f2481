#include "mova/tremor/cycles.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <sstream>

#include "../core/option_checks.hpp"
#include "mova/core/error.hpp"

namespace mova::tremor {
namespace {

std::string seconds(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f s", t);
  return buf;
}

// Mean and spread (√ of the summed per-axis variances) of acc and gyr over samples [b, e): the
// phone at rest, against which lift-off and put-down are found.
struct RestReference {
  Eigen::Vector3d acc_mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyr_mean = Eigen::Vector3d::Zero();
  double acc_spread = 0.0;
  double gyr_spread = 0.0;
};

double spread(const Samples3& x, Eigen::Index b, Eigen::Index e, const Eigen::Vector3d& mean) {
  if (e - b < 2) return 0.0;
  return std::sqrt((x.middleRows(b, e - b).rowwise() - mean.transpose()).squaredNorm() /
                   static_cast<double>(e - b - 1));
}

RestReference rest_reference(const ImuSamples& imu, Eigen::Index b, Eigen::Index e) {
  RestReference r;
  r.acc_mean = imu.acc.middleRows(b, e - b).colwise().mean().transpose();
  r.acc_spread = spread(imu.acc, b, e, r.acc_mean);
  if (imu.has_gyr()) {
    r.gyr_mean = imu.gyr.middleRows(b, e - b).colwise().mean().transpose();
    r.gyr_spread = spread(imu.gyr, b, e, r.gyr_mean);
  }
  return r;
}

// Floors of the held thresholds: an ideal (noise-free) sensor has a zero spread at rest.
constexpr double kAccFloor = 0.05;  // [m/s²]
constexpr double kGyrFloor = 0.01;  // [rad/s]

bool departs(const ImuSamples& imu, Eigen::Index k, const RestReference& rest, double sigmas) {
  const double acc_limit = std::max(sigmas * rest.acc_spread, kAccFloor);
  if ((imu.acc.row(k).transpose() - rest.acc_mean).norm() > acc_limit) return true;
  if (!imu.has_gyr()) return false;
  const double gyr_limit = std::max(sigmas * rest.gyr_spread, kGyrFloor);
  return (imu.gyr.row(k).transpose() - rest.gyr_mean).norm() > gyr_limit;
}

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double c = std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0);
  return std::acos(c) * 180.0 / std::numbers::pi;
}

// Lift-off and put-down inside [c.begin, c.end), from the rests before and after; when nothing
// departs from them (no movement at all) the whole span counts as held.
void find_held(const Recording& rec, const RestReference& before, const RestReference& after,
               double sigmas, MovementCycle& c) {
  const ImuSamples& imu = rec.imu();
  c.held_begin = c.begin;
  while (c.held_begin < c.end && !departs(imu, c.held_begin, before, sigmas)) ++c.held_begin;
  c.held_end = c.end;
  while (c.held_end > c.held_begin && !departs(imu, c.held_end - 1, after, sigmas)) --c.held_end;
  if (c.held_end - c.held_begin < 2) {
    c.held_begin = c.begin;
    c.held_end = c.end;
  }
  c.held_start_s = rec.t_s(c.held_begin);
  c.held_end_s = rec.t_s(c.held_end - 1);
  c.pose_change_deg = angle_deg(before.acc_mean, after.acc_mean);
}

void check_recording(const Recording& rec) {
  if (rec.imus.empty() || !rec.imu().has_acc()) {
    throw InputError("the recording has no accelerometer", Location{},
                     "movement cycles are found from acc_x, acc_y, acc_z");
  }
  if (rec.size() < 3) {
    throw InputError("the recording has " + std::to_string(rec.size()) + " samples", Location{},
                     "record the whole task: several seconds on the table, the cycles, and "
                     "several seconds on the table again");
  }
}

void report_pose_change(const MovementCycle& c, std::size_t number, const CycleOptions& o,
                        std::vector<std::string>& warnings) {
  if (c.pose_change_deg > o.max_pose_change_deg) {
    char buf[240];
    std::snprintf(buf, sizeof buf,
                  "cycle %zu (%.2f-%.2f s): the phone was put down tilted %.0f deg from the pose "
                  "it was picked up in (the task asks for the same position)",
                  number, c.start_s, c.end_s, c.pose_change_deg);
    warnings.emplace_back(buf);
  }
}

// "right,right,left,left,left" for n cycles: the first half right, the rest left.
std::string example_per_cycle(std::size_t n) {
  std::string out;
  for (std::size_t i = 0; i < n; ++i)
    out += std::string(i ? "," : "") + (i < n / 2 ? "right" : "left");
  return out;
}

}  // namespace

std::vector<Hand> parse_hands(std::string_view text) {
  std::vector<Hand> out;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t comma = std::min(text.find(',', pos), text.size());
    std::string word(text.substr(pos, comma - pos));
    word.erase(0, word.find_first_not_of(" \t"));
    word.erase(word.find_last_not_of(" \t") + 1);
    for (char& ch : word) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    // Core's table spells the hands (right/r, left/l); "unknown" is not a hand to assign.
    const std::optional<Hand> hand = find_enum<Hand>(word);
    if (hand && *hand != Hand::kUnknown) {
      out.push_back(*hand);
    } else {
      throw ConfigError("unknown hand '" + word + "' in '" + std::string(text) +
                        "' (TremorOptions::hands). Fix: give right or left, or a comma-separated "
                        "order such as right,left");
    }
    pos = comma + 1;
  }
  return out;
}

std::vector<TimeRange> parse_time_ranges(std::string_view text) {
  std::vector<TimeRange> out;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t comma = std::min(text.find(',', pos), text.size());
    const std::string item(text.substr(pos, comma - pos));
    TimeRange r;
    char tail = 0;
    if (std::sscanf(item.c_str(), " %lf : %lf %c", &r.start_s, &r.end_s, &tail) != 2 ||
        !std::isfinite(r.start_s) || !std::isfinite(r.end_s) || r.end_s <= r.start_s) {
      throw ConfigError("bad cycle range '" + item + "' in '" + std::string(text) +
                        "' (TremorOptions::cycle_ranges). Fix: give START:END in seconds with "
                        "END > START, ranges separated by commas, e.g. 2.5:8.1,11:16.4");
    }
    out.push_back(r);
    pos = comma + 1;
  }
  return out;
}

StationaryOptions cycle_rest_detection() {
  StationaryOptions o;
  o.min_duration_s = 0.5;
  return o;
}

void CycleOptions::validate() const {
  stationary.validate();
  const std::string_view fix = "use the default (CycleOptions{})";
  mova::detail::require_non_negative(min_cycle_s, "CycleOptions::min_cycle_s", fix);
  mova::detail::require_option(std::isfinite(max_cycle_s) && max_cycle_s > min_cycle_s,
                               "CycleOptions::max_cycle_s", "finite and > min_cycle_s", max_cycle_s,
                               fix);
  mova::detail::require_positive(max_pose_change_deg, "CycleOptions::max_pose_change_deg", fix);
  mova::detail::require_positive(held_threshold_sigma, "CycleOptions::held_threshold_sigma", fix);
  mova::detail::require_non_negative(rest_margin_s, "CycleOptions::rest_margin_s", fix);
}

CycleSegmentation find_movement_cycles(const Recording& rec, const CycleOptions& options) {
  options.validate();
  check_recording(rec);
  CycleSegmentation out;
  out.rests = detect_stationary(rec, options.stationary);
  const auto& rests = out.rests.segments;
  const ImuSamples& imu = rec.imu();
  const Eigen::VectorXd& t = rec.t_s;
  if (rests.empty()) {
    throw InputError("the phone is never at rest in this recording", Location{},
                     "the task starts and ends with the phone lying still on the table (at "
                     "least " +
                         seconds(options.stationary.min_duration_s) +
                         "); record that, or give the cycles (TremorOptions::cycle_ranges)");
  }
  if (rests.front().begin > 0 && t(rests.front().begin) - t(0) >= options.min_cycle_s) {
    out.warnings.push_back("the recording starts while the phone moves (until " +
                           seconds(rests.front().begin_s) +
                           "): that movement is not a closed cycle and was left out");
  }
  const auto margin =
      static_cast<Eigen::Index>(std::lround(options.rest_margin_s * out.rests.rate_hz));
  for (std::size_t i = 0; i + 1 < rests.size(); ++i) {
    const StationarySegment& a = rests[i];
    const StationarySegment& b = rests[i + 1];
    const double moving_s = b.begin_s - a.end_s;
    if (moving_s < options.min_cycle_s) {
      out.warnings.push_back("a movement of " + seconds(moving_s) + " at " + seconds(a.end_s) +
                             " is shorter than a cycle and was left out");
      continue;
    }
    MovementCycle c;
    c.begin = std::max(a.end - 1 - margin, a.begin + a.count() / 2);
    c.end = std::min(b.begin + 1 + margin, b.end - b.count() / 2);
    c.start_s = t(c.begin);
    c.end_s = t(c.end - 1);
    find_held(rec, rest_reference(imu, a.begin, a.end), rest_reference(imu, b.begin, b.end),
              options.held_threshold_sigma, c);
    const std::size_t number = out.cycles.size() + 1;
    report_pose_change(c, number, options, out.warnings);
    if (moving_s > options.max_cycle_s) {
      out.warnings.push_back("cycle " + std::to_string(number) + " (" + seconds(c.start_s) + "-" +
                             seconds(c.end_s) + ") lasts " + seconds(moving_s) +
                             ", longer than one lift to the ear: check it is one cycle, or give "
                             "the cycles (TremorOptions::cycle_ranges)");
    }
    out.cycles.push_back(c);
  }
  if (rests.back().end < rec.size() &&
      t(rec.size() - 1) - rests.back().end_s >= options.min_cycle_s) {
    out.warnings.push_back("the recording ends while the phone moves (from " +
                           seconds(rests.back().end_s) +
                           "): that movement is not a closed cycle and was left out");
  }
  if (out.cycles.empty()) {
    throw InputError("no closed movement cycle: found " + std::to_string(rests.size()) +
                         " rest(s) but no movement of at least " + seconds(options.min_cycle_s) +
                         " that starts and ends at rest",
                     Location{},
                     "each cycle must start and end with the phone lying still on the table; "
                     "or give the cycles (TremorOptions::cycle_ranges)");
  }
  return out;
}

CycleSegmentation cycles_from_ranges(const Recording& rec, const std::vector<TimeRange>& ranges,
                                     const CycleOptions& options) {
  options.validate();
  check_recording(rec);
  CycleSegmentation out;
  const ImuSamples& imu = rec.imu();
  const Eigen::VectorXd& t = rec.t_s;
  const Eigen::Index n = rec.size();
  const double rate = static_cast<double>(n - 1) / (t(n - 1) - t(0));
  const auto edge = std::max<Eigen::Index>(2, std::lround(0.2 * rate));
  double previous_end = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    const TimeRange& r = ranges[i];
    const std::string name = "cycle range " + std::to_string(i + 1) + " (" + seconds(r.start_s) +
                             "-" + seconds(r.end_s) + ")";
    if (r.start_s < t(0) || r.end_s > t(n - 1)) {
      throw InputError(
          name + " is outside the recording (" + seconds(t(0)) + "-" + seconds(t(n - 1)) + ")",
          Location{}, "give ranges inside the recording, in seconds of its t_s");
    }
    if (r.start_s < previous_end) {
      throw InputError(name + " overlaps or precedes the range before it", Location{},
                       "give the ranges in time order without overlap");
    }
    previous_end = r.end_s;
    MovementCycle c;
    c.begin = std::lower_bound(t.data(), t.data() + n, r.start_s) - t.data();
    c.end = std::upper_bound(t.data(), t.data() + n, r.end_s) - t.data();
    if (c.end - c.begin < 2 * edge + 1) {
      throw InputError(name + " has only " + std::to_string(c.end - c.begin) + " samples",
                       Location{}, "give a range that covers the whole lift to the ear and back");
    }
    c.start_s = t(c.begin);
    c.end_s = t(c.end - 1);
    const RestReference before = rest_reference(imu, c.begin, c.begin + edge);
    const RestReference after = rest_reference(imu, c.end - edge, c.end);
    const auto still = [&](const RestReference& ref) {
      return ref.acc_spread <= options.stationary.acc_std_max_m_s2 &&
             (!imu.has_gyr() || ref.gyr_spread <= options.stationary.gyr_norm_std_max_rad_s);
    };
    if (!still(before) || !still(after)) {
      out.warnings.push_back(name + " does not close: the phone is not at rest during its " +
                             std::string(!still(before) ? "first" : "last") +
                             " 0.2 s, so the double integration starts or ends with an unknown "
                             "velocity and the tremor amplitude near that end is unreliable");
    }
    find_held(rec, before, after, options.held_threshold_sigma, c);
    report_pose_change(c, i + 1, options, out.warnings);
    out.cycles.push_back(c);
  }
  if (out.cycles.empty()) {
    throw InputError("no cycle ranges were given", Location{},
                     "give at least one range (TremorOptions::cycle_ranges), or none to find "
                     "the cycles at the rests");
  }
  return out;
}

void assign_hands(std::vector<MovementCycle>& cycles, const std::vector<Hand>& hands) {
  if (hands.empty()) return;
  const std::size_t n = cycles.size();
  const std::size_t h = hands.size();
  if (h > n || n % h != 0) {
    std::ostringstream list;
    for (std::size_t i = 0; i < n; ++i) {
      list << (i ? ", " : "") << seconds(cycles[i].start_s) << "-" << seconds(cycles[i].end_s);
    }
    throw InputError(
        "found " + std::to_string(n) + " cycles (" + list.str() + ") but the hand order names " +
            std::to_string(h) + " hands: the cycles cannot be split into equal blocks",
        Location{},
        "give one hand per cycle (" + std::to_string(n) + " in TremorOptions::hands, e.g. " +
            example_per_cycle(n) + ") or choose the cycles (TremorOptions::cycle_ranges)");
  }
  const std::size_t block = n / h;
  for (std::size_t i = 0; i < n; ++i) cycles[i].hand = hands[i / block];
}

}  // namespace mova::tremor
