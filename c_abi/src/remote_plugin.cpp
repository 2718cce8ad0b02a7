// libftalloc_remote_plugin: a plugin (ftalloc/plugin.h) whose allocators live in another
// process, reached through the pipes of FTALLOC_REMOTE_FDS (remote_protocol.h). ftalloc.verify
// loads it into property_suites to judge Python classes. One process-wide channel: the suites
// call allocators from one thread.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>
#include <vector>

#include "remote_protocol.h"

namespace {

using ftalloc::remote::Message;
using ftalloc::remote::Op;

struct Channel {
  int read_fd = -1, write_fd = -1;
  std::mutex mutex;
};

Channel& TheChannel() {
  static Channel channel;
  return channel;
}

// One round trip; false when the other side is gone.
bool Call(Op op, std::int32_t index, const ftalloc_plugin_problem* problem, Message* reply) {
  Channel& channel = TheChannel();
  const std::lock_guard<std::mutex> lock(channel.mutex);
  Message request;
  request.Put(op);
  request.Put(index);
  if (problem != nullptr) ftalloc::remote::PutProblem(request, *problem);
  return request.Send(channel.write_fd) && reply->Receive(channel.read_fd);
}

struct Proxy {  // an instance: its index on the other side
  std::int32_t index;
};

void* Create(void* context) {
  Message reply;
  std::int32_t index = -1;
  const auto type = static_cast<std::int32_t>(reinterpret_cast<std::intptr_t>(context));
  if (!Call(Op::kCreate, type, nullptr, &reply) || !reply.Get(&index) || index < 0) return nullptr;
  return new Proxy{index};
}

void Destroy(void* instance) {
  auto* proxy = static_cast<Proxy*>(instance);
  Message reply;
  Call(Op::kDestroy, proxy->index, nullptr, &reply);
  delete proxy;
}

void Reset(void* instance) {
  Message reply;
  Call(Op::kReset, static_cast<Proxy*>(instance)->index, nullptr, &reply);
}

int Allocate(void* instance, const ftalloc_plugin_problem* problem, double* u, ftalloc_plugin_result* result) {
  Message reply;
  std::int32_t status = FTALLOC_NUMERICAL_FAILURE, iterations = 0, count = 0;
  const bool answered = Call(Op::kAllocate, static_cast<Proxy*>(instance)->index, problem, &reply) &&
                        reply.Get(&status) && reply.Get(&iterations) &&
                        reply.GetBytes(result->message, sizeof result->message) && reply.Get(&count) &&
                        count == problem->actuators &&
                        reply.GetBytes(u, sizeof(double) * static_cast<std::size_t>(count));
  if (!answered) {
    std::snprintf(result->message, sizeof result->message, "remote: the allocator's process did not answer");
    return FTALLOC_NUMERICAL_FAILURE;
  }
  result->message[sizeof result->message - 1] = '\0';
  result->iterations = iterations;
  return status;
}

bool OpenChannel() {
  const char* fds = std::getenv(ftalloc::remote::kFdsVariable);
  Channel& channel = TheChannel();
  return fds != nullptr && std::sscanf(fds, "%d,%d", &channel.read_fd, &channel.write_fd) == 2;
}

}  // namespace

extern "C" __attribute__((visibility("default"))) int ftalloc_plugin_register(int abi_version,
                                                                              ftalloc_plugin_host* host) {
  if (abi_version != FTALLOC_PLUGIN_ABI_VERSION) return FTALLOC_PLUGIN_ABI_VERSION;
  Message reply;
  std::int32_t count = 0;
  if (!OpenChannel() || !Call(Op::kHello, 0, nullptr, &reply) || !reply.Get(&count)) {
    std::fprintf(stderr, "ftalloc remote plugin: no allocator process on %s\n", ftalloc::remote::kFdsVariable);
    return FTALLOC_PLUGIN_ABI_VERSION;  // registers nothing: the host refuses the plugin, naming it
  }
  static std::vector<std::string> names, summaries;  // the descriptions' strings, for the process
  names.resize(static_cast<std::size_t>(count));
  summaries.resize(static_cast<std::size_t>(count));
  for (std::int32_t k = 0; k < count; ++k) {
    const auto at = static_cast<std::size_t>(k);
    ftalloc_plugin_allocator description{};
    if (!reply.GetString(&names[at]) || !reply.GetString(&summaries[at]) || !reply.Get(&description.traits)) break;
    description.name = names[at].c_str();
    description.summary = summaries[at].c_str();
    description.context = reinterpret_cast<void*>(static_cast<std::intptr_t>(k));
    description.create = Create;
    description.destroy = Destroy;
    description.allocate = Allocate;
    description.reset = Reset;
    host->add(host, &description);
  }
  return FTALLOC_PLUGIN_ABI_VERSION;
}
