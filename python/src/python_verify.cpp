#include "python_verify.h"

#include <dlfcn.h>
#include <fcntl.h>
#include <pybind11/stl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "python_allocator.h"
#include "remote_protocol.h"

extern char** environ;

namespace py = pybind11;

namespace ftalloc::python {
namespace {

std::string Joined(const std::vector<std::string>& parts) {
  std::string joined;
  for (const std::string& part : parts) joined += (joined.empty() ? "" : ",") + part;
  return joined;
}

// A kit program or library: $variable, else beside an installed module
// (<prefix>/<libdir>/python3/dist-packages → <prefix>/libexec/ftalloc/<file>), else the build's.
std::string KitFile(const char* variable, const char* file, const char* in_build) {
  if (const char* given = std::getenv(variable); given != nullptr && *given != '\0') return given;
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&KitFile), &info) != 0 && info.dli_fname != nullptr) {
    std::error_code ignored;
    const std::filesystem::path installed =
        std::filesystem::path(info.dli_fname).parent_path() / "../../../libexec/ftalloc" / file;
    if (std::filesystem::exists(installed, ignored)) return installed.lexically_normal().string();
  }
  return in_build;
}

// The child's environment: this process's, with `overrides` replacing or adding variables.
std::vector<std::string> Environment(const std::map<std::string, std::string>& overrides) {
  std::vector<std::string> variables;
  for (char** entry = environ; *entry != nullptr; ++entry) {
    const std::string variable = *entry;
    if (overrides.count(variable.substr(0, variable.find('='))) == 0) variables.push_back(variable);
  }
  for (const auto& [name, value] : overrides) variables.push_back(name + "=" + value);
  return variables;
}

// Two pipes: requests (the suites' proxies → here) and replies (here → the proxies). The
// child's ends stay open across exec, ours close on it.
struct Pipes {
  int request[2] = {-1, -1}, reply[2] = {-1, -1};
  bool Open() {
    if (pipe(request) != 0 || pipe(reply) != 0) return false;
    return fcntl(request[0], F_SETFD, FD_CLOEXEC) == 0 && fcntl(reply[1], F_SETFD, FD_CLOEXEC) == 0;
  }
  void Close() {
    for (int fd : {request[0], request[1], reply[0], reply[1]})
      if (fd >= 0) close(fd);
  }
};

py::dict Verify(py::object allocators, const std::vector<std::string>& suites, int cases,
                std::optional<unsigned long long> seed, const std::string& counterexamples) {
  const std::vector<std::string> names = py::isinstance<py::str>(allocators)
                                             ? std::vector<std::string>{allocators.cast<std::string>()}
                                             : allocators.cast<std::vector<std::string>>();
  if (names.empty()) throw py::value_error("allocators: name at least one");
  if (cases < 1) throw py::value_error("cases: must be ≥ 1");
  std::vector<ftalloc_plugin_allocator> served;  // the Python ones; others resolve in the suites
  for (const std::string& name : names)
    if (const ftalloc_plugin_allocator* description = PythonAllocatorDescription(name)) served.push_back(*description);
  const std::filesystem::path directory = std::filesystem::absolute(counterexamples);
  std::map<std::string, std::string> overrides{
      {"FTALLOC_TEST_ALLOCATORS", Joined(names)},
      {"FTALLOC_TEST_SUITES", Joined(suites)},
      {"RC_PARAMS", "max_success=" + std::to_string(cases) + (seed ? " seed=" + std::to_string(*seed) : "")},
      {"FTALLOC_REGRESSION_DIR", directory.string()}};
  Pipes pipes;
  if (!served.empty()) {
    if (!pipes.Open()) throw py::value_error(std::string("verify: pipe: ") + std::strerror(errno));
    overrides["FTALLOC_PLUGINS"] = KitFile("FTALLOC_REMOTE_PLUGIN", "libftalloc_remote_plugin.so", FTALLOC_REMOTE_PLUGIN_IN_BUILD);
    overrides[remote::kFdsVariable] = std::to_string(pipes.reply[0]) + "," + std::to_string(pipes.request[1]);
  }
  std::string program = KitFile("FTALLOC_PROPERTY_SUITES", "property_suites", FTALLOC_PROPERTY_SUITES_IN_BUILD);
  std::vector<std::string> variables = Environment(overrides);
  std::vector<char*> envp, argv{program.data(), nullptr};
  for (std::string& variable : variables) envp.push_back(variable.data());
  envp.push_back(nullptr);
  const auto started = std::filesystem::file_time_type::clock::now();
  py::module_::import("sys").attr("stdout").attr("flush")();
  py::module_::import("sys").attr("stderr").attr("flush")();
  pid_t child = -1;
  const int spawned = posix_spawn(&child, program.c_str(), nullptr, nullptr, argv.data(), envp.data());
  if (!served.empty()) {  // the child's ends are its own now
    close(pipes.reply[0]);
    close(pipes.request[1]);
    pipes.reply[0] = pipes.request[1] = -1;
  }
  if (spawned != 0) {
    pipes.Close();
    throw py::value_error("verify: cannot run " + program + ": " + std::strerror(spawned));
  }
  int status = 0;
  {
    py::gil_scoped_release release;  // each Python allocator call takes it back
    if (!served.empty()) remote::ServePluginAllocators(served, pipes.request[0], pipes.reply[1]);
    while (waitpid(child, &status, 0) < 0 && errno == EINTR) {
    }
  }
  pipes.Close();
  const int exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  std::vector<std::string> kept;
  std::error_code ignored;
  for (const auto& file : std::filesystem::directory_iterator(directory, ignored))
    if (file.path().extension() == ".json" && file.last_write_time(ignored) >= started) kept.push_back(file.path());
  py::dict result;
  result["passed"] = exit_code == 0;
  result["exit_code"] = exit_code;
  result["counterexamples"] = kept;
  return result;
}

}  // namespace

void AddVerifyBinding(py::module_& m) {
  m.def("verify", &Verify,
        "Runs ftalloc's property suites (the test kit's property_suites) on registered allocators — Python ones "
        "from register_allocator, built-in ones by name — and returns {passed, exit_code, counterexamples}: each "
        "failing property's shrunk case, as problem JSON. suites: conformance, metamorphic, warm_start, weight, "
        "exact (the allocators' traits decide which properties apply); the suites' report goes to standard output",
        py::arg("allocators"), py::kw_only(),
        py::arg("suites") = std::vector<std::string>{"conformance", "metamorphic", "warm_start", "weight", "exact"},
        py::arg("cases") = 100, py::arg("seed") = py::none(), py::arg("counterexamples") = "ftalloc_counterexamples");
}

}  // namespace ftalloc::python
