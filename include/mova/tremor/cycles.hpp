#pragma once
/// @file
/// @brief Movement cycles of Paper IV's task (thesis 8.2: pick the phone up from the table, move
///        it to the ear, put it back; three times with each hand), found at the stationary
///        periods between them or given as time ranges, and their hands (docs/tremor.md, step 3).
///
/// A cycle spans the movement between two rests plus the rest samples the stationary detector
/// leaves at its ends, so that it starts and ends at rest: the double integration (8.5)–(8.6)
/// starts from zero velocity. Inside it, the samples where the phone is held (from lift-off to
/// put-down) are found again more tightly, from the first to the last sample whose acceleration
/// or angular rate departs from the rests' noise: only these count for the amplitude chain and
/// the frequency, as the phone lying on the table has no tremor to measure.

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include "mova/core/hand.hpp"
#include "mova/core/recording.hpp"
#include "mova/core/stationary.hpp"

namespace mova::tremor {

/// @brief The hand that performed a cycle (core's Hand, shared with sim).
using mova::Hand;

/// @brief A hand order from text: "right", "left", or a comma-separated list of them (one per
///        block of cycles or one per cycle).
/// @throws ConfigError for anything else, naming the bad word
[[nodiscard]] std::vector<Hand> parse_hands(std::string_view text);

/// @brief A time range [start_s, end_s] given by the user.
struct TimeRange {
  double start_s = 0.0;  ///< [s]
  double end_s = 0.0;    ///< [s], > start_s
};

/// @brief Ranges from text "T0:T1,T2:T3,…" in seconds.
/// @throws ConfigError for a malformed list or a range whose end is not after its start
[[nodiscard]] std::vector<TimeRange> parse_time_ranges(std::string_view text);

/// @brief The rest detection of the segmentation: the defaults of StationaryOptions with
///        min_duration_s = 0.5 s (see CycleOptions::stationary).
[[nodiscard]] StationaryOptions cycle_rest_detection();

/// @brief Settings of the segmentation.
struct CycleOptions {
  /// Rest detection (docs/conventions.md) with a minimum detected duration of 0.5 s: the centred
  /// 0.5 s window shortens a rest by about 0.5 s, so that the phone put down for 1 s or more
  /// between two lifts separates them.
  StationaryOptions stationary = cycle_rest_detection();
  /// [s] movements between two rests that are shorter than this are bumps, not cycles; ≥ 0.
  double min_cycle_s = 1.0;
  /// [s] a longer movement is kept but reported: it is probably several cycles without a rest
  /// between them (a lift to the ear and back takes 3–6 s), or not the task at all;
  /// > min_cycle_s.
  double max_cycle_s = 15.0;
  /// [deg] the phone should be put back as it was picked up (thesis 8.2); a larger change of the
  /// direction of gravity in the sensor frame between the rest before and after is reported.
  double max_pose_change_deg = 20.0;
  /// [1] lift-off and put-down: the first and last samples whose |acc| or |gyr| departs from
  /// the neighbouring rest's mean by more than this many of the rest's standard deviations
  /// (with a floor, see the .cpp), > 0.
  double held_threshold_sigma = 6.0;
  /// [s] rest kept at each end of an automatically found cycle (at most half of that rest), ≥ 0.
  /// Longer than half the Savitzky–Golay window (0.5 s at the defaults), whose ends are fitted
  /// by one polynomial (mode interp), so that those ends fall on the table.
  double rest_margin_s = 0.6;

  /// @brief Throws ConfigError naming the violated constraint.
  void validate() const;
};

/// @brief One movement cycle, samples [begin, end) of the recording.
struct MovementCycle {
  Eigen::Index begin = 0;        ///< first sample (at rest)
  Eigen::Index end = 0;          ///< one past the last sample (at rest)
  Eigen::Index held_begin = 0;   ///< lift-off: first sample where the phone is held
  Eigen::Index held_end = 0;     ///< one past put-down
  double start_s = 0.0;          ///< [s] time of sample begin
  double end_s = 0.0;            ///< [s] time of sample end − 1
  Hand hand = Hand::kUnknown;    ///< who performed it
  double held_start_s = 0.0;     ///< [s] time of lift-off (sample held_begin)
  double held_end_s = 0.0;       ///< [s] time of put-down (sample held_end − 1)
  double pose_change_deg = 0.0;  ///< [deg] direction of gravity after vs before
};

/// @brief Cycles and what the user should know about them.
struct CycleSegmentation {
  std::vector<MovementCycle> cycles;  ///< in time order
  StationaryResult rests;             ///< the stationary detection used
  std::vector<std::string> warnings;  ///< left-out movements, open cycles, …
};

/// @brief Cycles between consecutive rests of IMU 0 of a regularly sampled recording.
///
/// Movement before the first rest or after the last one is not a closed cycle and is left out
/// with a warning; so are bumps shorter than min_cycle_s.
/// @param rec acc [m/s²] required, gyr [rad/s] used when present
/// @param options settings (validated)
/// @throws InputError when there is no rest at all (nothing defines the table pose) or no
///         closed cycle; ConfigError for bad options
[[nodiscard]] CycleSegmentation find_movement_cycles(const Recording& rec,
                                                     const CycleOptions& options = {});

/// @brief Cycles from time ranges given by the user, each snapped to the samples inside it.
///
/// A range whose first or last 0.2 s are not at rest is kept with a warning that it does not
/// close (the integration assumes zero velocity at its ends).
/// @param rec as find_movement_cycles()
/// @param ranges in time order, not overlapping, inside the recording
/// @param options settings (validated)
/// @throws InputError for a range outside the recording, overlapping or unordered ranges, or a
///         range with fewer than 3 samples
[[nodiscard]] CycleSegmentation cycles_from_ranges(const Recording& rec,
                                                   const std::vector<TimeRange>& ranges,
                                                   const CycleOptions& options = {});

/// @brief Assign hands: one hand for all cycles, one per cycle, or consecutive equal blocks in
///        the given order (e.g. right,left for three cycles with each hand, thesis 8.2).
/// @param hands the order; empty leaves every cycle kUnknown
/// @throws InputError when the number of cycles is not a multiple of the number of hands, with
///         the cycles found and how to fix it (give one hand per cycle, or --cycles)
void assign_hands(std::vector<MovementCycle>& cycles, const std::vector<Hand>& hands);

}  // namespace mova::tremor
