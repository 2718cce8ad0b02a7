#include "ftalloc/reference/output_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace ftalloc::reference {

OutputFile::OutputFile(std::string path)
    : path_(std::move(path)), temporary_(path_ + "." + std::to_string(getpid()) + ".partial") {
  errno = 0;
  stream_.open(temporary_, std::ios::binary | std::ios::trunc);
  open_errno_ = stream_.is_open() ? 0 : errno;
}

OutputFile::~OutputFile() {
  if (committed_) return;
  std::error_code ignored;
  std::filesystem::remove(temporary_, ignored);
}

bool OutputFile::Commit(std::string* error) {
  const auto fail = [&](const std::string& reason) {
    *error = "cannot write " + path_ + ": " + reason;
    std::error_code ignored;
    std::filesystem::remove(temporary_, ignored);
    return false;
  };
  std::error_code fs_error;
  if (std::filesystem::is_directory(path_, fs_error)) return fail("is a directory");
  if (!stream_.is_open()) return fail(open_errno_ != 0 ? std::strerror(open_errno_) : "cannot create " + temporary_);
  errno = 0;
  stream_.flush();
  stream_.close();  // close() flushes the last buffer: its failure is a lost write too
  if (stream_.fail()) return fail(errno != 0 ? std::strerror(errno) : "write failed");
  std::filesystem::rename(temporary_, path_, fs_error);
  if (fs_error) return fail(fs_error.message());
  committed_ = true;
  return true;
}

bool WriteOutputFile(const std::string& path, const std::string& content, std::string* error) {
  OutputFile file(path);
  file.stream() << content;
  return file.Commit(error);
}

}  // namespace ftalloc::reference
