// Plugin allocators served to another process over a pair of pipes: the remote plugin
// (remote_plugin.cpp) registers proxies in the process that runs the suites, and
// ServePluginAllocators answers their calls where the allocators live (a Python interpreter,
// ftalloc.verify). One request, one reply, in the machine's own byte order:
//   kHello                      → count, then per allocator: name, summary, ftalloc_traits
//   kCreate  type               → instance (−1: create failed)
//   kAllocate instance, problem → status, iterations, message, u
//   kReset / kDestroy instance  → 0
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ftalloc/plugin.h"

namespace ftalloc::remote {

enum class Op : std::int32_t { kHello = 0, kCreate = 1, kAllocate = 2, kReset = 3, kDestroy = 4 };

// FTALLOC_REMOTE_FDS="<read fd>,<write fd>": the proxies' ends of the pipes.
constexpr const char* kFdsVariable = "FTALLOC_REMOTE_FDS";

// Whole reads and writes (retried on EINTR); false at end of file or on an error.
bool WriteAll(int fd, const void* data, std::size_t size);
bool ReadAll(int fd, void* data, std::size_t size);

// A message assembled before one write, and read back in order.
class Message {
 public:
  template <typename T>
  void Put(const T& value) { PutBytes(&value, sizeof value); }
  void PutBytes(const void* data, std::size_t size);
  void PutString(const std::string& text);
  void PutDoubles(const double* values, int count) { PutBytes(values, sizeof(double) * static_cast<std::size_t>(count)); }
  bool Send(int fd) const;  // its size, then its bytes

  bool Receive(int fd);     // replaces the content with the next message
  template <typename T>
  bool Get(T* value) { return GetBytes(value, sizeof *value); }
  bool GetBytes(void* data, std::size_t size);
  bool GetString(std::string* text);
  bool GetDoubles(std::vector<double>* values, int count);

 private:
  std::vector<unsigned char> bytes_;
  std::size_t read_ = 0;
};

// The problem as sent: sizes, γ, every array. ReceivedProblem keeps the arrays it points into.
void PutProblem(Message& message, const ftalloc_plugin_problem& problem);
struct ReceivedProblem {
  ftalloc_plugin_problem problem{};
  std::vector<double> B, tau, lower, upper, preferred, inverse_weight, demand_weight, axis_force_scale;
  std::vector<unsigned char> free;
};
bool GetProblem(Message& message, ReceivedProblem* out);

// Answers the proxies' requests on in_fd/out_fd with `allocators` until in_fd closes.
void ServePluginAllocators(const std::vector<ftalloc_plugin_allocator>& allocators, int in_fd, int out_fd);

}  // namespace ftalloc::remote
