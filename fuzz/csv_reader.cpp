// Fuzz target: the CSV reader (read_csv, and read_recording's dispatch and resampling) on a file
// holding the input, plain or gzip-compressed; then the writer's promise that read_csv reads a
// written recording back exactly (include/mova/io/writer.hpp).
//
// Input: one byte of settings, then the file's bytes.
//   bit 0: gzip the bytes and name the file .csv.gz (the raw bytes are read by their content
//          anyway: a seed that is gzip data exercises the decompressor on broken streams)
//   bit 1: read_recording instead of read_csv; bit 2: resample; bit 3: allow gaps
//   bits 4–5: delimiter '\0' (detect), ',', ';', tab; bit 6: decimal comma; bit 7: rate 100 Hz

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "fuzz_support.hpp"
#include "mova/core/error.hpp"
#include "mova/io/reader.hpp"
#include "mova/io/recording_stream.hpp"
#include "mova/io/timing.hpp"
#include "mova/io/writer.hpp"

namespace {

std::string gzip(std::string_view bytes) {
  z_stream z{};
  // windowBits 15 + 16: a gzip header and trailer rather than zlib's.
  if (deflateInit2(&z, Z_DEFAULT_COMPRESSION, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    std::abort();
  std::string out(deflateBound(&z, bytes.size()) + 32, '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data()));
  z.avail_in = static_cast<uInt>(bytes.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  if (deflate(&z, Z_FINISH) != Z_STREAM_END) std::abort();
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

bool same(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    const double x = a.data()[i], y = b.data()[i];
    if (!(x == y || (std::isnan(x) && std::isnan(y)))) return false;
  }
  return true;
}

// The writer's promise: what it writes, read_csv reads back to the same numbers.
void check_round_trip(const mova::Recording& rec, bool allow_gaps) {
  const std::filesystem::path path = mova::fuzz::scratch_dir() / "written.csv";
  mova::io::write_recording_csv(path, rec);
  mova::io::ReadOptions options;
  options.allow_gaps = allow_gaps;
  const mova::Recording back = mova::io::read_csv(path, options);
  bool ok = same(rec.t_s, back.t_s) && rec.imus.size() == back.imus.size() &&
            rec.extra.size() == back.extra.size();
  for (std::size_t i = 0; ok && i < rec.imus.size(); ++i) {
    const auto &a = rec.imus[i], &b = back.imus[i];
    ok = same(a.acc, b.acc) && same(a.gyr, b.gyr) && same(a.mag, b.mag) &&
         a.acc_unit == b.acc_unit && a.gyr_unit == b.gyr_unit && a.mag_unit == b.mag_unit;
  }
  for (std::size_t i = 0; ok && i < rec.extra.size(); ++i) {
    ok = rec.extra[i].name == back.extra[i].name && same(rec.extra[i].values, back.extra[i].values);
  }
  if (!ok) {
    std::fprintf(stderr, "read_csv does not read back what write_recording_csv wrote\n");
    std::abort();
  }
}

bool same_recording(const mova::Recording& a, const mova::Recording& b) {
  bool ok = same(a.t_s, b.t_s) && a.imus.size() == b.imus.size() &&
            a.extra.size() == b.extra.size() && a.nominal_rate_hz == b.nominal_rate_hz;
  for (std::size_t i = 0; ok && i < a.imus.size(); ++i) {
    ok = same(a.imus[i].acc, b.imus[i].acc) && same(a.imus[i].gyr, b.imus[i].gyr) &&
         same(a.imus[i].mag, b.imus[i].mag);
  }
  for (std::size_t i = 0; ok && i < a.extra.size(); ++i) {
    ok = a.extra[i].name == b.extra[i].name && same(a.extra[i].values, b.extra[i].values);
  }
  return ok;
}

// RecordingStream's promise: a file whose first chunk is the whole file (fewer than 1000 lines)
// is read as read_recording reads it, in blocks of 3 samples from text chunks of 64 bytes.
void check_stream(const std::filesystem::path& path, const mova::io::ReadOptions& options,
                  const mova::Recording& whole) {
  std::vector<mova::Recording> blocks;
  std::vector<std::string> notes;
  try {
    mova::io::RecordingStream stream(path, options, 3, 64);
    mova::Recording block;
    while (stream.next(block)) blocks.push_back(block);
    notes = stream.notes();
  } catch (const mova::Error& e) {
    std::fprintf(stderr, "RecordingStream refuses what read_recording reads: %s\n", e.what());
    std::abort();
  }
  Eigen::Index at = 0;
  bool ok = notes == whole.provenance.notes;
  for (const mova::Recording& block : blocks) {
    ok = ok && at + block.size() <= whole.size() &&
         same_recording(block, mova::io::slice_samples(whole, at, at + block.size()));
    at += block.size();
  }
  if (!ok || at != whole.size()) {
    std::fprintf(stderr, "RecordingStream's blocks are not read_recording's samples\n");
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::uint8_t flags = data[0];
  const std::string_view bytes = mova::fuzz::as_text(data + 1, size - 1);

  mova::io::ReadOptions options;
  options.resample = (flags & 4) != 0;
  options.allow_gaps = (flags & 8) != 0;
  options.delimiter = "\0,;\t"[(flags >> 4) & 3];
  options.decimal_comma = (flags & 64) != 0;
  options.rate_hz = (flags & 128) != 0 ? 100.0 : 0.0;

  const bool gz = (flags & 1) != 0;
  const std::filesystem::path path =
      mova::fuzz::scratch_dir() / (gz ? "input.csv.gz" : "input.csv");
  if (gz) {
    mova::fuzz::write_file(path, gzip(bytes));
  } else {
    mova::fuzz::write_file(path, bytes);
  }
  mova::Recording rec;
  try {
    rec = (flags & 2) != 0 ? mova::io::read_recording(path, options)
                           : mova::io::read_csv(path, options);
    if (rec.size() >= 2) (void)mova::io::analyse_timing(rec);
  } catch (const mova::Error& e) {
    mova::fuzz::note_refusal(e);
    return 0;  // a documented outcome: the input is refused with a message
  }
  // Not inside the try: a recording that was read must be written and read back without error.
  check_round_trip(rec, options.allow_gaps);
  if ((flags & 2) != 0 && std::count(bytes.begin(), bytes.end(), '\n') < 1000) {
    check_stream(path, options, rec);
  }
  return 0;
}
