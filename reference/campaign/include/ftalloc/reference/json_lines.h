// JSON Lines files, plain or zstd-compressed, read and written a line at a time in bounded
// memory. A compressed file is a sequence of zstd frames, each ending at a line's end: a
// writer commits (ends a frame and flushes) so that a kill loses only the uncommitted lines,
// and `zstd -d`, pandas (compression="zstd") and these readers read every frame in turn.
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace ftalloc::reference {

enum class Compression { kNone, kZstd };

// "none" | "zstd"; nullopt otherwise.
std::optional<Compression> ParseCompression(std::string_view name);
const char* CompressionName(Compression compression);
// Whether this build has libzstd (else opening a kZstd writer or a compressed file fails, saying so).
bool ZstdAvailable();

// Reads complete lines of a plain or zstd file (detected by the magic 28 B5 2F FD, not the name).
class JsonLinesReader {
 public:
  JsonLinesReader();
  ~JsonLinesReader();
  JsonLinesReader(const JsonLinesReader&) = delete;
  JsonLinesReader& operator=(const JsonLinesReader&) = delete;

  // False with *error = "<path>: cannot open" (or "…: compressed with zstd, and this build has no libzstd").
  bool Open(const std::string& path, std::string* error);
  Compression compression() const;
  // The next complete line, without its '\n'. False at the end or on a read or decompression
  // error (then error() says it, naming the file). A last line without '\n', or cut off inside
  // a zstd frame, is not returned: truncated() is then true.
  bool Next(std::string* line);
  bool truncated() const;
  const std::string& error() const;
  // 1-based number of the line Next returned last.
  std::int64_t line_number() const;
  // File bytes up to the end of the last commit point whose lines have all been returned: the end
  // of the last complete line (plain) or of the last complete frame (zstd). After the whole file
  // has been read, a journal cut to this size holds exactly the complete lines, none half-written.
  std::uint64_t committed_bytes() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// Appends lines to a file, plain or as zstd frames.
class JsonLinesWriter {
 public:
  JsonLinesWriter();
  ~JsonLinesWriter();  // closes without reporting errors; call Close to learn them
  JsonLinesWriter(const JsonLinesWriter&) = delete;
  JsonLinesWriter& operator=(const JsonLinesWriter&) = delete;

  // Opens `path` for appending (created when absent; `truncate` empties it first). False with
  // *error = "cannot write <path>: <reason>"; kZstd without libzstd is an error saying so.
  bool Open(const std::string& path, Compression compression, bool truncate, std::string* error);
  // `line` and a '\n'; buffered, and inside the current frame when compressed.
  bool Write(std::string_view line);
  // Ends the current frame (nothing when no line was written since the last commit) and flushes
  // to the operating system: every line written so far survives a kill of the process.
  bool Commit();
  // Uncompressed bytes written since the last Commit.
  std::uint64_t uncommitted_bytes() const;
  // Commits and closes. False with *error = "writing <path> failed: <reason>".
  bool Close(std::string* error);
  bool ok() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// Appends the bytes of file `from` to `to` (raw: a compressed file's frames stay frames).
bool AppendFileBytes(const std::string& from, const std::string& to, std::string* error);

}  // namespace ftalloc::reference
