// What every output file records so that a result can be traced and reproduced.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace ftalloc::reference {

std::string Version();     // ftalloc's version, from CMake's project()
std::string GitCommit();   // the source tree's commit at build time, "-dirty" if modified
std::string Machine();     // host name, CPU model and core count of the machine running now
// The shipped data (vehicles, scenarios, regressions): $FTALLOC_DATA_DIR when set (an installed
// package: <prefix>/share/ftalloc/data), else the source tree's data/ at build time.
std::string DataDirectory();
// {"ftalloc_version", "git_commit", "machine", "created_utc"}.
nlohmann::json Provenance();

}  // namespace ftalloc::reference
