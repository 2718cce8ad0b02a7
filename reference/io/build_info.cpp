#include "ftalloc/reference/build_info.h"

#include <cstdlib>
#include <unistd.h>

#include <chrono>
#include <ctime>
#include <fstream>
#include <thread>

#include "build_info_values.h"

namespace ftalloc::reference {

std::string DataDirectory() {
  const char* directory = std::getenv("FTALLOC_DATA_DIR");
  return directory != nullptr && *directory != '\0' ? directory : FTALLOC_DATA_DIR;
}

std::string Version() { return FTALLOC_VERSION; }
std::string GitCommit() { return FTALLOC_GIT_COMMIT; }

std::string Machine() {
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  std::string cpu = "unknown CPU";
  std::ifstream cpuinfo("/proc/cpuinfo");
  for (std::string line; std::getline(cpuinfo, line);) {
    if (line.rfind("model name", 0) == 0) {
      cpu = line.substr(line.find(':') + 2);
      break;
    }
  }
  return std::string(host) + ", " + cpu + ", " + std::to_string(std::thread::hardware_concurrency()) +
         " cores";
}

nlohmann::json Provenance() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return {{"ftalloc_version", Version()}, {"git_commit", GitCommit()}, {"machine", Machine()},
          {"created_utc", stamp}};
}

}  // namespace ftalloc::reference
