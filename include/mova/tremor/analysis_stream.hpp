#pragma once
/// @file
/// @brief The spectra part of analyse_tremor() over a recording read in blocks
///        (io::RecordingStream), in memory that does not grow with the recording's length
///        (docs/tremor.md, "Memory").

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "mova/core/recording.hpp"
#include "mova/io/recording_stream.hpp"
#include "mova/tremor/analysis.hpp"

namespace mova::tremor {

/// @brief Opens the recording anew at its first sample: the streamed spectra read it twice
///        (the whole signal's linear trend (8.3) first, then the segments).
using RecordingStreamOpener = std::function<io::RecordingStream()>;

/// @brief What the streamed analysis saw of the recording besides the analysis.
struct StreamedRecording {
  Eigen::Index samples = 0;        ///< samples of the recording
  std::vector<std::string> notes;  ///< the reader's notes, complete
  Recording first_block;           ///< the first block, for checks that look at a prefix
};

/// @brief analyse_tremor() of a recording read block by block, when it computes only the
///        spectra: TremorOptions::spectra_only, or a recording without gyroscope.
///
/// Holds one block, the first block and per axis a TremorSpectraStream (nfft/2 + 1 sums and one
/// Welch segment), whatever the recording's length. The result equals analyse_tremor() of the
/// whole recording to rounding (the linear trend from running sums; ≤ 1e-12 of the largest
/// PSD value, tests/tremor/spectral_stream_test.cpp), with the same warnings.
/// @param open opens the recording (called twice)
/// @param options settings (validated)
/// @param seen if given, filled with the sample count, notes and first block
/// @return nullopt when the recording needs analyse_tremor() on the whole of it (which then
///         gives the result or the error): a gyroscope without spectra_only (the time domain),
///         irregular time stamps or a possible gap (a step longer than 5 times the shortest,
///         so resampling or contiguous parts), a resampling rate that differs from the
///         recording's, a missing (non-finite) or overflowing sample, raw counts, fewer
///         samples than one Welch segment
/// @throws InputError / ConfigError of the reader and of bad options
[[nodiscard]] std::optional<TremorAnalysis> analyse_tremor_spectra_streamed(
    const RecordingStreamOpener& open, const TremorOptions& options,
    StreamedRecording* seen = nullptr);

}  // namespace mova::tremor
