#include "text_source.hpp"

#include <zlib.h>

#include <algorithm>
#include <array>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "mova/core/error.hpp"
#include "text_table.hpp"

namespace mova::io::detail {

namespace {

using File = std::unique_ptr<std::FILE, int (*)(std::FILE*)>;

// Chunks read ahead of the parser: enough to keep the inflating thread busy while a chunk is
// parsed, few enough that memory stays a few chunks whatever the file's length.
constexpr std::size_t kQueuedChunks = 3;

Location file_location(const std::filesystem::path& path) {
  return Location{path.string(), {}, {}, {}, {}};
}

bool all_zero(const unsigned char* data, std::size_t size) {
  return std::all_of(data, data + size, [](unsigned char c) { return c == 0; });
}

}  // namespace

struct TextSource::Shared {
  std::filesystem::path path;
  std::uint64_t max_bytes = 0;
  std::size_t chunk_bytes = 0;
  bool gzip = false;
  File file{nullptr, &std::fclose};

  std::mutex mutex;
  std::condition_variable changed;
  std::deque<std::string> queue;
  bool finished = false;  // the producer has pushed its last chunk (or failed)
  bool stop = false;      // the consumer has gone
  std::exception_ptr error;
  std::thread thread;

  std::deque<std::string> spare;  // chunks the consumer is done with, for their memory

  // The text on its way to the consumer: appended to `out`, handed on in chunks of whole lines
  // (the part after the last line break starts the next chunk), so that the consumer never
  // copies or splits. Buffers come back through `spare`: no page faults, no zero-filling.
  std::string out;
  std::uint64_t handed_on = 0;  // bytes handed on before `out`

  std::string fresh_buffer() {
    std::string buffer;
    {
      const std::lock_guard lock(mutex);
      if (!spare.empty()) {
        buffer = std::move(spare.front());
        spare.pop_front();
      }
    }
    buffer.clear();
    buffer.reserve(chunk_bytes);
    return buffer;
  }

  // Hands a chunk to the consumer, waiting while the queue is full; false when it has gone.
  bool push(std::string chunk) {
    std::unique_lock lock(mutex);
    changed.wait(lock, [&] { return stop || queue.size() < kQueuedChunks; });
    if (stop) return false;
    queue.push_back(std::move(chunk));
    changed.notify_all();
    return true;
  }

  // Hands on the whole lines of `out` once it is full (`last`: everything); false when the
  // consumer has gone. A line longer than a chunk stays until its end arrives.
  bool hand_on(std::size_t next_append, bool last) {
    if (out.empty() || (!last && out.size() + next_append <= chunk_bytes)) return true;
    std::size_t end = out.size() - 1;
    if (!last) {
      end = out.rfind('\n');
      if (end == std::string::npos) {
        out.reserve(out.size() * 2);
        return true;
      }
    }
    std::string next = fresh_buffer();
    next.append(out, end + 1);
    out.resize(end + 1);
    handed_on += out.size();
    const bool wanted = push(std::move(out));
    out = std::move(next);
    return wanted;
  }

  void read_plain() {
    std::vector<char> buffer(std::min<std::size_t>(chunk_bytes, 1 << 18));
    out = fresh_buffer();
    while (true) {
      const std::size_t got = std::fread(buffer.data(), 1, buffer.size(), file.get());
      if (got == 0) break;
      out.append(buffer.data(), got);
      if (!hand_on(buffer.size(), false)) return;
    }
    hand_on(0, true);
  }

  // Inflate with the raw zlib stream API (not gzread) so that a file that ends before the gzip
  // trailer is reported instead of silently yielding a shorter table.
  void read_gzip() {
    z_stream stream{};
    // 15 + 32: a zlib or gzip header, detected automatically.
    if (inflateInit2(&stream, 15 + 32) != Z_OK) {
      throw Error("zlib could not be initialised while reading '" + path.string() + "'");
    }
    struct End {
      z_stream* stream;
      ~End() { inflateEnd(stream); }
    } end{&stream};
    auto damaged = [&](const std::string& what) {
      throw InputError(what, file_location(path),
                       "the .gz file is incomplete or corrupt: copy or download it again, or "
                       "check it with 'gzip -t'");
    };
    std::vector<unsigned char> in(1 << 18);
    // Inflated into `buffer`, appended to `out` (reserved, not filled: a small file touches
    // only the memory it needs).
    std::vector<unsigned char> buffer(std::min<std::size_t>(chunk_bytes, 1 << 18));
    out = fresh_buffer();
    int status = Z_OK;
    bool padding = false;
    // Checked as the text grows, so that a small file that inflates to gigabytes (a "gzip
    // bomb", or a damaged one) stops at the limit instead of filling the memory.
    auto produced = [&](std::size_t bytes) {
      const unsigned char* first = buffer.data();
      if (handed_on + out.size() + bytes > max_bytes) {
        throw InputError("the .gz file inflates to more than " + std::to_string(max_bytes) +
                             " bytes (the limit, ReadOptions::max_decompressed_bytes)",
                         file_location(path),
                         "if the recording really is this large, raise the limit "
                         "(ReadOptions::max_decompressed_bytes) or split it; otherwise the "
                         "file is damaged or not a recording");
      }
      // Text never holds a zero byte: a stream of them (the usual gzip bomb) or a binary file
      // fails in its first chunk instead of at the size limit.
      if (const void* zero = std::memchr(first, 0, bytes); zero != nullptr) {
        const std::uint64_t offset =
            handed_on + out.size() +
            static_cast<std::uint64_t>(static_cast<const unsigned char*>(zero) - first);
        throw InputError("the .gz file holds binary data, not text (a zero byte at byte " +
                             std::to_string(offset) + " of its content)",
                         file_location(path),
                         "give a gzip-compressed CSV in UTF-8 (or ASCII) text; a UTF-16 export "
                         "must be saved again as UTF-8");
      }
      out.append(reinterpret_cast<const char*>(first), bytes);
    };
    auto inflate_some = [&] {
      stream.next_out = buffer.data();
      stream.avail_out = static_cast<uInt>(buffer.size());
      status = inflate(&stream, Z_NO_FLUSH);
      if (status != Z_OK && status != Z_STREAM_END && status != Z_BUF_ERROR) {
        damaged(std::string("the compressed data are damaged (zlib: ") +
                (stream.msg != nullptr ? stream.msg : "error") + ")");
      }
      const std::size_t bytes = buffer.size() - stream.avail_out;
      produced(bytes);
      return bytes;
    };
    while (true) {
      const std::size_t got = std::fread(in.data(), 1, in.size(), file.get());
      if (got == 0) break;
      stream.next_in = in.data();
      stream.avail_in = static_cast<uInt>(got);
      while (stream.avail_in > 0) {
        if (status == Z_STREAM_END) {
          // Zero bytes after the last member (tape or block padding) are ignored.
          if (padding || stream.next_in[0] == 0) {
            if (!all_zero(stream.next_in, stream.avail_in)) {
              damaged("data after the zero padding that follows the compressed stream");
            }
            padding = true;
            stream.avail_in = 0;
            break;
          }
          inflateReset(&stream);  // a further gzip member follows
        }
        inflate_some();
        if (status == Z_BUF_ERROR && stream.avail_out != 0) {
          damaged("the compressed data are damaged (zlib: no progress)");
        }
        if (!hand_on(buffer.size(), false)) return;
      }
    }
    // Drain output that did not fit in the last call.
    while (status == Z_OK || status == Z_BUF_ERROR) {
      if (!hand_on(buffer.size(), false)) return;
      if (inflate_some() == 0) break;
    }
    if (status != Z_STREAM_END) damaged("the compressed stream ends early (truncated .gz)");
    hand_on(0, true);
  }

  void run() {
    try {
      if (gzip) {
        read_gzip();
      } else {
        read_plain();
      }
    } catch (...) {
      const std::lock_guard lock(mutex);
      error = std::current_exception();
    }
    const std::lock_guard lock(mutex);
    finished = true;
    changed.notify_all();
  }
};

TextSource::TextSource(const std::filesystem::path& path, std::uint64_t max_decompressed_bytes,
                       std::size_t chunk_bytes)
    : shared_(std::make_unique<Shared>()) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError(
        "no such file", file_location(path),
        "check the path; a recording is a .csv or .csv.gz file or an app-export folder");
  }
  Shared& s = *shared_;
  s.path = path;
  s.max_bytes = max_decompressed_bytes;
  s.chunk_bytes = std::max<std::size_t>(chunk_bytes, 1);
  s.file.reset(std::fopen(path.c_str(), "rb"));
  if (!s.file) {
    throw InputError("cannot open the file", file_location(path),
                     "check the path and the read permission");
  }
  std::array<unsigned char, 2> magic{};
  const std::size_t got = std::fread(magic.data(), 1, magic.size(), s.file.get());
  std::rewind(s.file.get());
  // By content, not by name: a gzip file named .csv is read too.
  s.gzip = got == 2 && magic[0] == 0x1f && magic[1] == 0x8b;
  if (!s.gzip && to_lower(path.extension().string()) == ".gz") {
    if (got == 0) {
      throw InputError("the .gz file is empty", file_location(path),
                       "the .gz file is incomplete: copy or download it again");
    }
    throw InputError("the file is named .gz but is not gzip data", file_location(path),
                     "not gzip data: rename it to '" + path.stem().string() +
                         "' if it is plain text (e.g. .csv), or compress it with gzip");
  }
  s.thread = std::thread([&s] { s.run(); });
}

TextSource::~TextSource() {
  {
    const std::lock_guard lock(shared_->mutex);
    shared_->stop = true;
  }
  shared_->changed.notify_all();
  shared_->thread.join();
}

bool TextSource::gzip() const { return shared_->gzip; }

bool TextSource::next(std::string& chunk) {
  std::unique_lock lock(shared_->mutex);
  // The previous chunk's memory goes back to the reading thread.
  if (chunk.capacity() > 0 && shared_->spare.size() < kQueuedChunks) {
    shared_->spare.push_back(std::move(chunk));
  }
  chunk = std::string();
  if (done_) return false;
  shared_->changed.wait(lock, [&] { return !shared_->queue.empty() || shared_->finished; });
  if (!shared_->queue.empty()) {
    chunk = std::move(shared_->queue.front());
    shared_->queue.pop_front();
    shared_->changed.notify_all();
    return true;
  }
  done_ = true;
  if (shared_->error) std::rethrow_exception(shared_->error);
  return false;
}

}  // namespace mova::io::detail
