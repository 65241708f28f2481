#pragma once
// A recording read block by block for the commands that run in constant memory (info, stats):
// the blocks of io::RecordingStream, with the samples in which a sensor has a gap of its own
// left out and noted as InputOptions::read (io::drop_incomplete_samples) does.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "input_options.hpp"
#include "mova/io/recording_stream.hpp"

namespace mova::cli {

class CompleteBlocks {
 public:
  /// Samples per block: large enough that most recordings are one block (their statistics
  /// then need no estimate of the rate before the end), small enough for the memory budget
  /// (2^18 samples of 9 channels ≈ 21 MB).
  static constexpr Eigen::Index kBlockSamples = Eigen::Index{1} << 18;

  /// kBlockSamples, or the environment's MOVA_BLOCK_SAMPLES (a positive integer: for tests that
  /// make a short file span many blocks).
  [[nodiscard]] static Eigen::Index default_block_samples();

  /// Reads the first block (errors of the header and the first samples are thrown here).
  explicit CompleteBlocks(const io::ReadOptions& options, const std::filesystem::path& path,
                          Eigen::Index block_samples = default_block_samples());

  /// The first sample of the first block: its IMUs, units, extra columns and provenance, what
  /// every block has.
  [[nodiscard]] const Recording& first() const { return header_; }
  /// Whether the first block is the whole recording (then its length and rate are known).
  [[nodiscard]] bool first_is_whole() const { return first_is_whole_; }

  /// The next block of complete samples (the first block first); false at the end.
  bool next(Recording& block);

  /// Complete samples handed out so far (the index of the next block's first sample).
  [[nodiscard]] Eigen::Index samples() const { return kept_; }
  /// The reader's notes and those on the samples left out; complete after next() gave false.
  [[nodiscard]] std::vector<std::string> notes() const;

 private:
  struct Missing {  // the samples a sensor misses (NaN: inside a gap of its own stream)
    std::string name;
    Eigen::Index count = 0;
    std::size_t spans = 0;
    std::string listed;  // the first three spans
    bool open = false;   // a span runs on at the end of the last block
    double open_begin_s = 0.0;
    double last_missing_s = 0.0;
  };
  void close_span(Missing& m) const;
  Recording drop_incomplete(const Recording& block);

  io::RecordingStream stream_;
  Recording first_;
  Recording header_;
  std::optional<Recording> second_;  // read ahead to know whether the first is the whole
  bool first_is_whole_ = false;
  enum class State { kFirst, kSecond, kStream, kEnded };
  State state_ = State::kFirst;
  Eigen::Index kept_ = 0;
  Eigen::Index read_ = 0;
  std::vector<Missing> missing_;
};

/// Appends the samples of `block` (t_s, IMU samples, extra columns) to `to`, which starts as
/// a copy of the first block without streams.
void append_samples(Recording& to, const Recording& block);

/// The samples the plausibility checks (check_plausibility: units, gravity, bias) look at in
/// a recording read in blocks: the first 2^18 (44 min at 100 Hz), ~70 MB with their work.
inline constexpr Eigen::Index kPlausibilitySamples = Eigen::Index{1} << 18;
/// Appends the samples of `block` to `prefix` up to kPlausibilitySamples.
void add_to_prefix(Recording& prefix, const Recording& block);
/// The note that says the checks looked at the prefix only.
[[nodiscard]] std::string prefix_note(const Recording& prefix);

}  // namespace mova::cli
