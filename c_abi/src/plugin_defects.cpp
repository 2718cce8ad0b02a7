#include "plugin_defects.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <map>
#include <mutex>
#include <new>
#include <string>

#include "plugin_problem_json.h"

namespace ftalloc::plugins {
namespace {

struct PluginCall {
  const char* library = nullptr;
  const char* allocator = nullptr;
  const ftalloc_plugin_problem* problem = nullptr;
};
thread_local PluginCall current_call;

constexpr int kCrashSignals[] = {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT};
// The report's text: static, so the handler needs neither the heap nor much stack.
char crash_text[1 << 16];
alignas(16) char crash_stack[1 << 16];  // the handler's stack: a stack overflow can report too

void WriteAll(const char* text, std::size_t length) {
  while (length > 0) {
    const ssize_t wrote = write(STDERR_FILENO, text, length);
    if (wrote <= 0) return;
    text += wrote;
    length -= static_cast<std::size_t>(wrote);
  }
}

void OnCrash(int signal_number) {
  const PluginCall call = current_call;
  if (call.allocator != nullptr) {
    const int head = std::snprintf(crash_text, sizeof crash_text,
                                   "ftalloc: plugin defect: allocator '%s' of %s crashed (%s) on this problem:\n",
                                   call.allocator, call.library, strsignal(signal_number));
    if (head > 0 && static_cast<std::size_t>(head) < sizeof crash_text) {
      std::size_t length = static_cast<std::size_t>(head);
      length += WriteProblemJson(*call.problem, crash_text + length, sizeof crash_text - length - 1);
      if (length > sizeof crash_text - 2) length = sizeof crash_text - 2;
      crash_text[length++] = '\n';
      WriteAll(crash_text, length);
    }
  }
  signal(signal_number, SIG_DFL);  // the process dies of the signal, as it would have
  raise(signal_number);
}

struct DefectRecord {
  long count = 0;
  std::string library, what, problem_json;
};

std::mutex defects_mutex;
std::map<std::string, DefectRecord> defects;  // by allocator name
std::atomic<long> defect_count{0};

}  // namespace

PluginCallScope::PluginCallScope(const char* library, const char* allocator,
                                 const ftalloc_plugin_problem* problem) noexcept {
  current_call = PluginCall{library, allocator, problem};
}

PluginCallScope::~PluginCallScope() { current_call = PluginCall{}; }

void InstallPluginCrashReport() noexcept {
  static std::once_flag once;
  std::call_once(once, [] {
    stack_t stack{};
    stack.ss_sp = crash_stack;
    stack.ss_size = sizeof crash_stack;
    sigaltstack(&stack, nullptr);
    struct sigaction action {};
    action.sa_handler = OnCrash;
    action.sa_flags = SA_ONSTACK | SA_RESETHAND;
    sigemptyset(&action.sa_mask);
    for (int signal_number : kCrashSignals) sigaction(signal_number, &action, nullptr);
  });
}

void RecordPluginDefect(const char* library, const char* allocator, const char* what,
                        const ftalloc_plugin_problem& problem) noexcept {
  defect_count.fetch_add(1, std::memory_order_relaxed);
  try {
    const std::lock_guard<std::mutex> lock(defects_mutex);
    DefectRecord& record = defects[allocator];
    if (record.count++ == 0) {
      record.library = library;
      record.what = what;
      record.problem_json.resize(WriteProblemJson(problem, nullptr, 0) + 1);
      WriteProblemJson(problem, record.problem_json.data(), record.problem_json.size());
      record.problem_json.pop_back();  // the NUL
    }
  } catch (const std::bad_alloc&) {
    // The count above stands; the description is lost with the memory.
  }
}

long PluginDefectCount() noexcept { return defect_count.load(std::memory_order_relaxed); }

void PrintPluginDefects(std::FILE* out) {
  const std::lock_guard<std::mutex> lock(defects_mutex);
  for (const auto& [allocator, record] : defects) {
    std::fprintf(out, "ftalloc: plugin defect: allocator '%s' of %s gave %ld defective answer%s; the first: %s, on this problem:\n%s\n",
                 allocator.c_str(), record.library.c_str(), record.count, record.count == 1 ? "" : "s",
                 record.what.c_str(), record.problem_json.c_str());
  }
}

}  // namespace ftalloc::plugins
