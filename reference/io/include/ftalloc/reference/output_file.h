// Output files that are complete or absent: the content goes to a temporary file beside the
// destination (same directory, so the rename cannot cross file systems) and is renamed over
// it only once every byte is written, flushed and closed without error.
#pragma once

#include <fstream>
#include <string>

namespace ftalloc::reference {

class OutputFile {
 public:
  // Opens "<path>.<pid>.partial" for writing; a failure shows in Commit.
  explicit OutputFile(std::string path);
  ~OutputFile();  // removes the temporary file unless committed
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  std::ostream& stream() { return stream_; }
  const std::string& path() const { return path_; }
  // Closes, checks and renames. False with *error = "cannot write <path>: <reason>".
  bool Commit(std::string* error);

 private:
  std::string path_, temporary_;
  std::ofstream stream_;
  int open_errno_ = 0;
  bool committed_ = false;
};

// The whole of `content` to `path` through an OutputFile.
bool WriteOutputFile(const std::string& path, const std::string& content, std::string* error);

}  // namespace ftalloc::reference
