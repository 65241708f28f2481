#pragma once
/// @file
/// @brief The operations on recordings, in one place for every area and both front-ends:
///        per-sensor timing and quality analysis, merging sensor streams onto one time base,
///        cropping, contiguous segments and splitting, and resampling onto a regular grid.
///
/// Gaps: a step in a stream's time stamps longer than TimingOptions::gap_periods (5) of its
/// median periods. No sensor is interpolated across a gap of its own stream (merge_streams
/// writes NaN there); drop_incomplete_samples() then leaves those samples out, and the
/// recording is processed as the contiguous segments between its time gaps.

#include <Eigen/Core>
#include <cstddef>
#include <limits>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "mova/core/gravity.hpp"
#include "mova/core/recording.hpp"

namespace mova::io {

/// @brief Thresholds of analyse_timing.
struct TimingOptions {
  double regular_tolerance = 0.05;     ///< [fraction of the median period] |dt − median| allowed
                                       ///< for "regular", in (0, 1)
  double gap_periods = 5.0;            ///< [median periods] a step longer than this is a gap, > 1
  std::size_t saturation_min_run = 3;  ///< [samples] consecutive identical extreme samples that
                                       ///< flag saturation, >= 2

  /// @brief Throws mova::ConfigError naming the violated constraint.
  void validate() const;
};

/// @brief A step in the time stamps longer than TimingOptions::gap_periods median periods.
struct TimeGap {
  Eigen::Index sample = 0;  ///< index (in its stream) of the first sample after the gap
  double duration_s = 0.0;  ///< [s] t(sample) − t(sample − 1)
  double begin_s = 0.0;     ///< [s] t(sample − 1): the last sample before the gap
  double end_s = 0.0;       ///< [s] t(sample): the first sample after it
};

/// @brief Time-stamp statistics of one stream of samples: a sensor file of an export, or the
///        common time stamps of a recording whose sensors were sampled together.
struct StreamTiming {
  std::string sensor;  ///< "acc", "gyr", "mag"; "all" for a recording with one time base
  std::string source;  ///< file the stream was read from
  Eigen::Index samples = 0;
  double first_s = 0.0;         ///< [s] first time stamp
  double last_s = 0.0;          ///< [s] last time stamp
  double median_dt_s = 0.0;     ///< [s] median step
  double min_dt_s = 0.0;        ///< [s]
  double max_dt_s = 0.0;        ///< [s]
  double median_rate_hz = 0.0;  ///< [Hz] 1 / median_dt_s
  bool regular = false;         ///< every step within regular_tolerance of the median, gaps aside
  std::vector<TimeGap> gaps;    ///< steps longer than gap_periods median periods

  [[nodiscard]] double longest_gap_s() const;  ///< [s] 0 without gaps
  [[nodiscard]] double total_gap_s() const;    ///< [s] summed durations of the gaps
  /// @brief One line: sensor, file, samples, rate, regularity, gaps (count, longest, total and
  ///        the first few spans in seconds).
  [[nodiscard]] std::string summary_line() const;
};

/// @brief A run of identical samples at a channel's extreme value (probably clipped).
struct SaturationRun {
  std::size_t imu = 0;            ///< sensor index in Recording::imus
  std::string channel;            ///< "acc_x", "gyr_z", "mag_y", ...
  Eigen::Index first_sample = 0;  ///< index of the first sample of the run
  Eigen::Index length = 0;        ///< [samples]
  double value = 0.0;             ///< the repeated value, in the stored unit
};

/// @brief Per axis, the levels at which a channel clips (+inf / −inf where it does not).
struct ClippingLevels {
  Eigen::Vector3d upper = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d lower = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());
  [[nodiscard]] bool any() const;                  ///< some axis clips
  [[nodiscard]] double largest_magnitude() const;  ///< the largest finite |level| (0 if none)
};

/// @brief The one rule for saturation, shared by every area: an axis clips at its maximum
///        (minimum) when that value is held for at least `min_run` consecutive samples — a real
///        signal does not repeat its extreme exactly — and longer than any other value is held
///        (a sensor updated more slowly than the recording repeats every value), and when
///        |value| >= min_range (no sensor has a smaller range; below it a repeated extreme is
///        coarse quantisation, as in exported CSVs). Both rails are checked (ADCs clip at +max
///        and at −max or −max − 1 count).
/// @param samples N×3, finite
/// @param min_range [the samples' unit] 0 for no floor
/// @param min_run [samples] >= 2
[[nodiscard]] ClippingLevels clipping_levels(const Samples3& samples, double min_range,
                                             std::size_t min_run = 3);

/// @brief Per sample, whether any axis is at or beyond its clipping level.
[[nodiscard]] std::vector<bool> clipped_samples(const Samples3& samples,
                                                const ClippingLevels& levels);

/// @brief The smallest ranges of MEMS parts (about ±2 g, ±125 °/s): the floors of
///        clipping_levels for the accelerometer [m/s²] and the gyroscope [rad/s].
inline constexpr double kMinAccRange_m_s2 = 1.9 * kStandardGravity;
inline constexpr double kMinGyrRange_rad_s = 2.0;

/// @brief Time-stamp statistics and warnings about a recording.
struct TimingReport {
  Eigen::Index samples = 0;               ///< number of samples
  double median_dt_s = 0.0;               ///< [s] median time step
  double min_dt_s = 0.0;                  ///< [s] shortest step
  double max_dt_s = 0.0;                  ///< [s] longest step
  double median_rate_hz = 0.0;            ///< [Hz] 1 / median_dt_s
  bool regular = false;                   ///< every step within regular_tolerance of the median
  std::vector<TimeGap> gaps;              ///< steps longer than gap_periods median periods
  std::vector<SaturationRun> saturation;  ///< warnings: possibly clipped samples
  /// Each sensor stream's own timing, before merging (Recording::streams), or one entry for
  /// the recording's common time stamps ("all") when its sensors were sampled together.
  std::vector<StreamTiming> streams;

  /// @brief A few lines for a terminal: one line per stream, the merged time base, saturation.
  [[nodiscard]] std::string brief_report() const;
};

/// @brief Analyse the time stamps (and saturation) of a recording.
/// @param recording at least two samples
/// @param options thresholds
/// @throws mova::InputError for non-finite, repeated or decreasing time stamps (with the sample)
[[nodiscard]] TimingReport analyse_timing(const Recording& recording,
                                          const TimingOptions& options = {});

/// @brief Time-stamp statistics of one stream.
/// @param t_s [s] finite, strictly increasing, at least two
/// @param sensor, source for the report and messages
[[nodiscard]] StreamTiming analyse_stream(const Eigen::VectorXd& t_s, std::string sensor,
                                          std::string source, const TimingOptions& options = {});

/// @brief analyse_stream in a single pass: time stamps fed in order, block by block, in memory
///        that does not grow with the recording's length.
///
/// Kept: the count of each distinct step value (a recording at a steady clock has a handful;
/// the median, the shortest and longest step and the regularity come exactly from it), and
/// the steps longer than 2.5 median periods of the stamps seen so far (the candidates for the
/// gaps, 40 bytes each). Beyond 2^18 distinct step values (a jittery clock with nanosecond
/// stamps) the counts are merged onto a grid of step values whose spacing doubles as needed
/// (at most 2^-30 of the median step before the first doubling): the median is then exact to
/// that spacing, and exact() is false. A gap is missed only if the median step of the first
/// half of the stamps seen at some point was more than twice the final one (the rate rose
/// more than twofold); gaps_not_located() then counts them.
class StreamTimingAccumulator {
 public:
  explicit StreamTimingAccumulator(const TimingOptions& options = {});

  /// @brief Adds time stamps that follow those added before.
  /// @param t_s [s] finite, strictly increasing, and after the last stamp added
  /// @param skip_seen leave out the stamps not after the last one added (the blocks of a
  ///        RecordingStream repeat a sensor stream's stamp just outside each end)
  /// @throws mova::InputError for a non-finite, repeated or decreasing stamp (with the sample)
  void add(const Eigen::Ref<const Eigen::VectorXd>& t_s, bool skip_seen = false);

  [[nodiscard]] Eigen::Index samples() const { return samples_; }
  /// @brief The timing of the stamps added; at least two.
  [[nodiscard]] StreamTiming finish(std::string sensor, std::string source) const;
  [[nodiscard]] bool exact() const { return quantum_ == 0.0; }
  /// @brief Steps longer than gap_periods median periods that were not kept (see the class).
  [[nodiscard]] Eigen::Index gaps_not_located() const;

 private:
  struct Candidate {
    Eigen::Index sample;
    double dt, begin_s, end_s;
  };
  void add_step(double dt, Eigen::Index sample, double begin_s, double end_s);
  void refresh_threshold();
  void coarsen();
  [[nodiscard]] double median_step() const;

  TimingOptions options_;
  Eigen::Index samples_ = 0;
  double first_s_ = 0.0;
  double last_s_ = 0.0;
  double min_dt_ = 0.0;
  double max_dt_ = 0.0;
  std::unordered_map<double, Eigen::Index> counts_;  // step value → how often it occurs
  Eigen::Index* last_count_ = nullptr;  // the count of the last step value (steps repeat)
  double last_key_ = 0.0;
  double quantum_ = 0.0;  // 0: the counts are exact
  std::vector<Candidate> candidates_;
  double candidate_threshold_ = 0.0;  // [s] steps longer than this are kept
  Eigen::Index next_refresh_ = 1024;  // [steps] when the threshold is next updated
};

/// @brief The saturation rule of clipping_levels in a single pass over one 3-axis channel,
///        with the runs at the clipping levels (find_saturation): per axis the current extremes
///        and the runs held at them (at least min_run samples; those at an extreme that is
///        later exceeded are dropped), and the three longest-held other values.
class ClippingAccumulator {
 public:
  explicit ClippingAccumulator(double min_range = 0.0, std::size_t min_run = 3);
  /// @param samples M×3, finite; their first row is sample `samples_added()` of the channel
  void add(const Eigen::Ref<const Samples3>& samples);
  [[nodiscard]] Eigen::Index samples_added() const { return samples_; }
  [[nodiscard]] ClippingLevels levels() const;
  /// @brief The runs at the clipping levels, as find_saturation lists them (axis by axis,
  ///        upper level first, in sample order), labelled with `imu` and `sensor`.
  [[nodiscard]] std::vector<SaturationRun> runs(std::size_t imu, std::string_view sensor) const;

 private:
  struct Run {
    double value = 0.0;
    Eigen::Index first = 0;
    Eigen::Index length = 0;
  };
  struct Axis {
    double hi = -std::numeric_limits<double>::infinity();
    double lo = std::numeric_limits<double>::infinity();
    Run open;                     // the run in progress (length 0 before the first sample)
    Eigen::Index hi_longest = 0;  // longest closed run at hi
    Eigen::Index lo_longest = 0;
    std::vector<Run> hi_runs;  // closed runs at hi of at least min_run samples
    std::vector<Run> lo_runs;
    std::vector<Run> holds;  // the <= 3 values with the longest runs (length > 1), one each
  };
  static void close(Axis& axis, const Run& run, std::size_t min_run);
  [[nodiscard]] std::vector<Axis> closed() const;  // the axes with their open run closed

  double min_range_;
  std::size_t min_run_;
  Eigen::Index samples_ = 0;
  std::vector<Axis> axes_ = std::vector<Axis>(3);
};

/// @brief analyse_timing in a single pass over the blocks of a recording (a RecordingStream's,
///        or the whole recording as one block), in memory that does not grow with its length
///        (see StreamTimingAccumulator and ClippingAccumulator).
class TimingAccumulator {
 public:
  explicit TimingAccumulator(const TimingOptions& options = {});
  /// @brief The next block: the same IMUs, sensors and streams as the first.
  void add(const Recording& block);
  [[nodiscard]] Eigen::Index samples() const { return merged_.samples(); }
  /// @throws mova::InputError with fewer than two samples
  [[nodiscard]] TimingReport finish() const;
  /// @brief Gaps that could not be located, over all streams (see StreamTimingAccumulator).
  [[nodiscard]] Eigen::Index gaps_not_located() const;

 private:
  TimingOptions options_;
  std::string source_;
  StreamTimingAccumulator merged_;
  std::vector<std::pair<std::string, std::string>> stream_names_;  // sensor, source
  std::vector<StreamTimingAccumulator> streams_;
  struct Channel {
    std::size_t imu;
    std::string sensor;
    ClippingAccumulator clipping;
  };
  std::vector<Channel> channels_;
  bool started_ = false;
};

/// @brief Throws mova::InputError when any stream of the recording (or its common time
///        stamps) has a gap: names the sensor, its file, the time span of the first gap, how
///        many there are and the fixes: `fix`, or when empty the general ones (accept them and
///        process the contiguous segments, crop, or split).
void require_no_gaps(const Recording& recording, double gap_periods = TimingOptions{}.gap_periods,
                     std::string_view fix = {});

/// @brief Merge one-sensor recordings (a phone export's files, each a one-IMU recording with
///        only its acc, gyr or mag) onto the time stamps of the first: the span all of them
///        cover is kept, each other sensor is interpolated linearly between its own samples and
///        is NaN inside its own gaps (never interpolated across one). Recording::streams keeps
///        each part's own time stamps. Notes of the parts are kept, prefixed with their file
///        (with their sensor when all parts come from one file: the streams of a multi-rate
///        file; the result's source is then that file, otherwise the parts' folder).
/// @param parts at least one; each with strictly increasing time stamps
/// @param gap_periods [median periods of each part] what counts as a gap
/// @throws mova::InputError when the parts do not overlap in time
[[nodiscard]] Recording merge_streams(const std::vector<Recording>& parts,
                                      double gap_periods = TimingOptions{}.gap_periods);

/// @brief The samples with from_s <= t <= to_s (streams and extra columns too), with a note.
///        An end that falls inside a gap of a sensor's own stream moves to that gap's edge
///        (noted), as the span all sensors cover is kept at a recording's start and end.
/// @throws mova::ConfigError for a non-finite or empty range; mova::InputError when fewer than
///         two samples fall inside (the message gives the recording's span)
[[nodiscard]] Recording crop(const Recording& recording, double from_s, double to_s);

/// @brief Samples [begin, end) of a recording (each stream cropped to their time span and the
///        one sample of it just outside each end, so that a gap across an end stays visible).
[[nodiscard]] Recording slice_samples(const Recording& recording, Eigen::Index begin,
                                      Eigen::Index end);

/// @brief Leaves out the samples in which any sensor is NaN (inside a gap of its own stream,
///        see merge_streams), with a note naming each sensor and the spans left out.
[[nodiscard]] Recording drop_incomplete_samples(const Recording& recording);

/// @brief A half-open range of sample indices [begin, end).
struct SampleSpan {
  Eigen::Index begin = 0;
  Eigen::Index end = 0;
  [[nodiscard]] Eigen::Index size() const { return end - begin; }
};

/// @brief The contiguous segments of a recording: the sample ranges between its time gaps
///        (steps longer than gap_periods median periods). One segment without gaps.
[[nodiscard]] std::vector<SampleSpan> contiguous_segments(
    const Recording& recording, double gap_periods = TimingOptions{}.gap_periods);

/// @brief Throws mova::InputError when the recording's time stamps have a gap (after
///        drop_incomplete_samples, where a sensor was missing): for methods that need one
///        contiguous stretch. `method` names it in the message ("the joint-centre estimate").
void require_contiguous(const Recording& recording, std::string_view method);

/// @brief How split() cuts a recording.
struct SplitOptions {
  bool at_gaps = true;           ///< cut at every gap (samples with a sensor in a gap are left out)
  double every_s = 0.0;          ///< [s] also cut into pieces of this duration, >= 0 (0 = no)
  Eigen::Index min_samples = 2;  ///< pieces with fewer samples are left out, >= 2

  /// @brief Throws mova::ConfigError naming the violated constraint.
  void validate() const;
};

/// @brief Split a recording into contiguous pieces (each a Recording with its own notes).
/// @throws mova::InputError when the recording has gaps and at_gaps is false, or when no
///         piece has min_samples samples
[[nodiscard]] std::vector<Recording> split(const Recording& recording,
                                           const SplitOptions& options = {});

/// @brief The median rate of the time stamps rounded to a whole Hz (at least 1 Hz).
/// @param recording at least two samples
/// @return [Hz]
[[nodiscard]] double default_resample_rate_hz(const Recording& recording);

/// @brief Linear interpolation of every IMU channel and extra column onto t0 + k / rate_hz,
///        k = 0, 1, … while inside the recording (numpy.interp semantics; NaN in an extra
///        column stays NaN next to it). Sets `resampled`, `nominal_rate_hz` and a note.
/// @param recording strictly increasing time stamps, at least two samples
/// @param rate_hz [Hz] the new rate, finite and > 0
[[nodiscard]] Recording resample(const Recording& recording, double rate_hz);

}  // namespace mova::io
