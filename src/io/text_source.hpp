#pragma once
// Internal to src/io: the text of a file (plain or gzip) delivered in chunks of whole lines, read
// and inflated on a second thread so that decompression overlaps with parsing, in memory that
// does not grow with the file (a bounded queue of chunks).

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

namespace mova::io::detail {

/// Reads `path` on a thread of its own into a queue of at most a few chunks of about
/// `chunk_bytes`; next() hands them out cut after a line break, so that every chunk holds whole
/// lines (the last may lack its final line break). gzip data are recognised by their magic
/// bytes 1f 8b whatever the name, inflated with zlib's stream API (concatenated members and zero
/// padding after the last accepted, as gzip -t does). Errors that the constructor cannot see
/// (damaged or truncated compressed data, more than `max_decompressed_bytes`, a zero byte in
/// gzip text) are thrown by next() after the chunks that preceded them, as InputError naming
/// the file. zlib rather than libdeflate: libdeflate inflates whole buffers only (the whole
/// file and its whole text in memory), zlib streams. Measured in CPU time on a BROAD .csv.gz
/// (9.8 MB of text): zlib 25 ms, libdeflate 11 ms, the parser 60–80 ms; on this thread zlib is
/// hidden behind the parser, so the faster inflater would not shorten a read.
class TextSource {
 public:
  /// @throws InputError: no such file, cannot be opened, named .gz but not gzip data, empty .gz
  TextSource(const std::filesystem::path& path, std::uint64_t max_decompressed_bytes,
             std::size_t chunk_bytes = std::size_t{4} << 20);
  ~TextSource();
  TextSource(const TextSource&) = delete;
  TextSource& operator=(const TextSource&) = delete;

  /// Whether the file is gzip data.
  [[nodiscard]] bool gzip() const;

  /// The next chunk of whole lines into `chunk` (replaced: its memory is reused for a later
  /// chunk); false, `chunk` empty, at the end.
  bool next(std::string& chunk);

 private:
  struct Shared;
  std::unique_ptr<Shared> shared_;
  bool done_ = false;
};

}  // namespace mova::io::detail
