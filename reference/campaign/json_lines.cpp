#include "ftalloc/reference/json_lines.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <deque>
#include <utility>
#include <vector>

#if FTALLOC_HAVE_ZSTD
#include <zstd.h>
#endif

namespace ftalloc::reference {
namespace {

constexpr std::size_t kChunkBytes = 128 * 1024;
// Decoded bytes of one frame held back until the frame ends, so that lines of a frame cut off by
// a kill are not returned. The campaign writers commit every MiB of text (plus at most one case);
// a larger frame (another tool's) releases its lines as they are decoded, so that a merge of many
// such files holds 4 MiB per input, not the frame.
constexpr std::size_t kFrameHoldBytes = 4 * 1024 * 1024;
// A 1 MiB window: each reader of a merge decodes into a buffer this size (level 3 would take 2 MiB).
constexpr int kZstdWindowLog = 20;
constexpr unsigned char kZstdMagic[4] = {0x28, 0xB5, 0x2F, 0xFD};
constexpr int kZstdLevel = 3;

std::string Reason() { return errno != 0 ? std::strerror(errno) : "unknown error"; }

}  // namespace

std::optional<Compression> ParseCompression(std::string_view name) {
  if (name == "none") return Compression::kNone;
  if (name == "zstd") return Compression::kZstd;
  return std::nullopt;
}

const char* CompressionName(Compression compression) {
  return compression == Compression::kZstd ? "zstd" : "none";
}

bool ZstdAvailable() {
#if FTALLOC_HAVE_ZSTD
  return true;
#else
  return false;
#endif
}

// ---------------------------------------------------------------------------------------------
// Reader: file bytes → input_ → (zstd) decoded bytes in held_ → lines. Offsets named *_decoded
// count decoded bytes from the file's start; held_[0] is decoded byte base_.
struct JsonLinesReader::State {
  std::string path;
  std::FILE* file = nullptr;
  Compression compression = Compression::kNone;
  std::string error;
  bool truncated = false;
  bool done = false;
  std::int64_t line_number = 0;
  std::uint64_t committed = 0;

  std::vector<char> input = std::vector<char>(kChunkBytes);
  std::size_t in_size = 0, in_pos = 0;
  std::uint64_t consumed_before = 0;  // file bytes before input[0]

  std::string held;
  std::uint64_t base = 0;
  std::size_t pos = 0;          // start of the next line in held
  std::size_t scan = 0;         // held[pos, scan) holds no '\n'
  std::size_t release_end = 0;  // lines are taken from held[0, release_end) only
  std::uint64_t returned_end_decoded = 0;

  // Frame ends (decoded offset, file offset) not yet committed; a frame without '\n' replaces
  // the one before it, as both commit with the same line.
  std::deque<std::pair<std::uint64_t, std::uint64_t>> frame_ends;
  bool newline_in_frame = false;
  bool frame_open = false;
#if FTALLOC_HAVE_ZSTD
  ZSTD_DCtx* dctx = nullptr;
  std::vector<char> output = std::vector<char>(ZSTD_DStreamOutSize());
#endif

  ~State() {
    if (file != nullptr) std::fclose(file);
#if FTALLOC_HAVE_ZSTD
    ZSTD_freeDCtx(dctx);
#endif
  }

  bool ReadInput() {
    consumed_before += in_size;
    in_pos = 0;
    errno = 0;
    in_size = std::fread(input.data(), 1, input.size(), file);
    if (in_size == 0 && std::ferror(file)) error = path + ": read failed: " + Reason();
    return in_size > 0;
  }

  void Compact() {
    if (pos == 0) return;
    held.erase(0, pos);
    base += pos;
    scan -= pos;
    release_end -= pos;
    pos = 0;
  }

  void AdvanceCommit() {
    while (!frame_ends.empty() && frame_ends.front().first <= returned_end_decoded) {
      committed = frame_ends.front().second;
      frame_ends.pop_front();
    }
  }

  void EndFrame(std::uint64_t file_offset) {
    const std::uint64_t end_decoded = base + held.size();
    if (!frame_ends.empty() && !newline_in_frame) frame_ends.pop_back();
    frame_ends.emplace_back(end_decoded, file_offset);
    newline_in_frame = false;
    release_end = held.size();
    AdvanceCommit();
  }

  bool TakeLine(std::string* line) {
    const std::size_t from = std::max(scan, pos);
    const void* newline = from < release_end ? std::memchr(held.data() + from, '\n', release_end - from) : nullptr;
    if (newline == nullptr) {
      scan = std::max(from, release_end);
      return false;
    }
    const std::size_t end = static_cast<const char*>(newline) - held.data();
    line->assign(held, pos, end - pos);
    pos = scan = end + 1;
    returned_end_decoded = base + pos;
    ++line_number;
    if (compression == Compression::kNone) {
      committed = returned_end_decoded;
    } else {
      AdvanceCommit();
    }
    return true;
  }

  bool FillPlain() {
    if (in_pos == in_size && !ReadInput()) return false;
    held.append(input.data() + in_pos, in_size - in_pos);
    in_pos = in_size;
    release_end = held.size();
    return true;
  }

  // Decodes until some bytes come out or a frame ends; false at the end of the file or on error.
  bool FillZstd() {
#if FTALLOC_HAVE_ZSTD
    for (;;) {
      bool at_eof = false;
      if (in_pos == in_size && !ReadInput()) {
        if (!error.empty() || !frame_open) return false;
        at_eof = true;  // the decoder may still hold output of the last frame
      }
      ZSTD_inBuffer in{input.data(), in_size, in_pos};
      ZSTD_outBuffer out{output.data(), output.size(), 0};
      const std::size_t hint = ZSTD_decompressStream(dctx, &out, &in);
      in_pos = in.pos;
      if (ZSTD_isError(hint)) {
        error = path + ": zstd: " + ZSTD_getErrorName(hint);
        return false;
      }
      held.append(output.data(), out.pos);
      if (std::memchr(output.data(), '\n', out.pos) != nullptr) newline_in_frame = true;
      frame_open = hint != 0;  // 0: the frame is decoded and flushed, ending at in.pos
      if (!frame_open) EndFrame(consumed_before + in_pos);
      if (held.size() - release_end > kFrameHoldBytes) release_end = held.size();
      if (out.pos > 0 || !frame_open) return true;
      if (at_eof) return false;
    }
#else
    return false;
#endif
  }

  bool Fill() {
    Compact();
    return compression == Compression::kZstd ? FillZstd() : FillPlain();
  }
};

JsonLinesReader::JsonLinesReader() : state_(std::make_unique<State>()) {}
JsonLinesReader::~JsonLinesReader() = default;

bool JsonLinesReader::Open(const std::string& path, std::string* error) {
  state_ = std::make_unique<State>();
  State& s = *state_;
  s.path = path;
  const auto fail = [&](const std::string& message) {
    s.error = message;
    s.done = true;
    if (error != nullptr) *error = message;
    return false;
  };
  s.file = std::fopen(path.c_str(), "rb");
  if (s.file == nullptr) return fail(path + ": cannot open");
  if (!s.ReadInput() && !s.error.empty()) return fail(s.error);
  const bool zstd = s.in_size >= 4 && std::memcmp(s.input.data(), kZstdMagic, 4) == 0;
  if (!zstd) return true;
  s.compression = Compression::kZstd;
#if FTALLOC_HAVE_ZSTD
  s.dctx = ZSTD_createDCtx();
  if (s.dctx == nullptr) return fail(path + ": zstd: cannot create a decompression context");
  return true;
#else
  return fail(path + ": compressed with zstd, and this build has no libzstd");
#endif
}

Compression JsonLinesReader::compression() const { return state_->compression; }

bool JsonLinesReader::Next(std::string* line) {
  State& s = *state_;
  if (s.file == nullptr) return false;
  for (;;) {
    if (s.TakeLine(line)) return true;
    if (s.done) return false;
    if (!s.Fill()) {
      s.done = true;
      s.truncated = s.error.empty() && (s.pos < s.held.size() || s.frame_open);
      return false;
    }
  }
}

bool JsonLinesReader::truncated() const { return state_->truncated; }
const std::string& JsonLinesReader::error() const { return state_->error; }
std::int64_t JsonLinesReader::line_number() const { return state_->line_number; }
std::uint64_t JsonLinesReader::committed_bytes() const { return state_->committed; }

// ---------------------------------------------------------------------------------------------
struct JsonLinesWriter::State {
  std::string path;
  std::FILE* file = nullptr;
  Compression compression = Compression::kNone;
  std::uint64_t uncommitted = 0;
  bool ok = false;
  std::string error;
#if FTALLOC_HAVE_ZSTD
  ZSTD_CCtx* cctx = nullptr;
  std::vector<char> output = std::vector<char>(ZSTD_CStreamOutSize());
#endif

  ~State() {
    if (file != nullptr) {
      Commit();
      std::fclose(file);
    }
#if FTALLOC_HAVE_ZSTD
    ZSTD_freeCCtx(cctx);
#endif
  }

  bool Fail(const std::string& reason) {
    if (ok) error = "writing " + path + " failed: " + reason;
    ok = false;
    return false;
  }

  bool Put(const char* data, std::size_t size) {
    errno = 0;
    if (std::fwrite(data, 1, size, file) != size) return Fail(Reason());
    return true;
  }

  // Feeds `data` to the frame; ZSTD_e_end also ends it and writes everything it holds.
  bool Compress(std::string_view data, bool end_frame) {
#if FTALLOC_HAVE_ZSTD
    ZSTD_inBuffer in{data.data(), data.size(), 0};
    const ZSTD_EndDirective mode = end_frame ? ZSTD_e_end : ZSTD_e_continue;
    for (;;) {
      ZSTD_outBuffer out{output.data(), output.size(), 0};
      const std::size_t remaining = ZSTD_compressStream2(cctx, &out, &in, mode);
      if (ZSTD_isError(remaining)) return Fail(std::string("zstd: ") + ZSTD_getErrorName(remaining));
      if (!Put(output.data(), out.pos)) return false;
      if (end_frame ? remaining == 0 : in.pos == in.size) return true;
    }
#else
    (void)data;
    (void)end_frame;
    return Fail("this build has no libzstd");
#endif
  }

  bool Write(std::string_view line) {
    if (!ok) return false;
    uncommitted += line.size() + 1;
    if (compression == Compression::kZstd) return Compress(line, false) && Compress("\n", false);
    return Put(line.data(), line.size()) && Put("\n", 1);
  }

  bool Commit() {
    if (!ok) return false;
    if (compression == Compression::kZstd && uncommitted > 0 && !Compress({}, true)) return false;
    uncommitted = 0;
    errno = 0;
    if (std::fflush(file) != 0) return Fail(Reason());
    return true;
  }

  bool Open(bool truncate) {
    errno = 0;
    file = std::fopen(path.c_str(), truncate ? "wb" : "ab");
    if (file == nullptr) {
      error = "cannot write " + path + ": " + Reason();
      return false;
    }
    std::setvbuf(file, nullptr, _IOFBF, kChunkBytes);
    if (compression == Compression::kZstd) {
#if FTALLOC_HAVE_ZSTD
      cctx = ZSTD_createCCtx();
      if (cctx == nullptr || ZSTD_isError(ZSTD_CCtx_setParameter(cctx, ZSTD_c_compressionLevel, kZstdLevel)) ||
          ZSTD_isError(ZSTD_CCtx_setParameter(cctx, ZSTD_c_checksumFlag, 1)) ||
          ZSTD_isError(ZSTD_CCtx_setParameter(cctx, ZSTD_c_windowLog, kZstdWindowLog))) {
        error = "cannot write " + path + ": zstd: cannot create a compression context";
        return false;
      }
#endif
    }
    ok = true;
    return true;
  }
};

JsonLinesWriter::JsonLinesWriter() : state_(std::make_unique<State>()) {}
JsonLinesWriter::~JsonLinesWriter() = default;

bool JsonLinesWriter::Open(const std::string& path, Compression compression, bool truncate, std::string* error) {
  state_ = std::make_unique<State>();
  State& s = *state_;
  s.path = path;
  s.compression = compression;
  if (compression == Compression::kZstd && !ZstdAvailable()) {
    s.error = "cannot write " + path + ": zstd compression, and this build has no libzstd";
  } else if (s.Open(truncate)) {
    return true;
  }
  if (error != nullptr) *error = s.error;
  return false;
}

bool JsonLinesWriter::Write(std::string_view line) { return state_->file != nullptr && state_->Write(line); }
bool JsonLinesWriter::Commit() { return state_->file != nullptr && state_->Commit(); }
std::uint64_t JsonLinesWriter::uncommitted_bytes() const { return state_->uncommitted; }
bool JsonLinesWriter::ok() const { return state_->ok; }

bool JsonLinesWriter::Close(std::string* error) {
  State& s = *state_;
  if (s.file != nullptr) {
    s.Commit();
    errno = 0;
    if (std::fclose(s.file) != 0) s.Fail(Reason());
    s.file = nullptr;
  }
  if (!s.ok && error != nullptr) *error = s.error;
  return s.ok;
}

// ---------------------------------------------------------------------------------------------
bool AppendFileBytes(const std::string& from, const std::string& to, std::string* error) {
  const auto fail = [&](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  errno = 0;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> source(std::fopen(from.c_str(), "rb"), &std::fclose);
  if (source == nullptr) return fail("cannot read " + from + ": " + Reason());
  errno = 0;
  std::FILE* target = std::fopen(to.c_str(), "ab");
  if (target == nullptr) return fail("cannot write " + to + ": " + Reason());
  std::vector<char> chunk(kChunkBytes);
  std::string message;
  for (;;) {
    errno = 0;
    const std::size_t size = std::fread(chunk.data(), 1, chunk.size(), source.get());
    if (size == 0 && std::ferror(source.get())) message = "reading " + from + " failed: " + Reason();
    if (size == 0) break;
    errno = 0;
    if (std::fwrite(chunk.data(), 1, size, target) != size) {
      message = "writing " + to + " failed: " + Reason();
      break;
    }
  }
  errno = 0;
  if (std::fclose(target) != 0 && message.empty()) message = "writing " + to + " failed: " + Reason();
  return message.empty() || fail(message);
}

}  // namespace ftalloc::reference
