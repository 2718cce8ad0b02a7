// The optional output files of the commands (--json, --csv, --claims): written only when the
// option was given, complete or absent (reference::OutputFile), then "wrote <path>".
#pragma once

#include <functional>
#include <iostream>
#include <ostream>
#include <string>

#include "commands.h"
#include "ftalloc/reference/output_file.h"

namespace ftalloc::cli {

// kExitOk (also when `path` is empty: nothing asked), or kExitInternalFailure after printing
// "ftalloc <command>: <option>: <reason>" on standard error.
inline int WriteRequestedFile(const std::string& command, const std::string& option, const std::string& path,
                              const std::function<void(std::ostream&)>& write) {
  if (path.empty()) return kExitOk;
  reference::OutputFile file(path);
  write(file.stream());
  if (std::string error; !file.Commit(&error)) {
    std::cerr << "ftalloc " << command << ": " << option << ": " << error << '\n';
    return kExitInternalFailure;
  }
  std::cout << "wrote " << path << '\n';
  return kExitOk;
}

}  // namespace ftalloc::cli
