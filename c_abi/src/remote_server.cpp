// ServePluginAllocators (remote_protocol.h): the allocators' side of the remote plugin.
#include <cstring>
#include <vector>

#include "remote_protocol.h"

namespace ftalloc::remote {
namespace {

struct Instance {
  const ftalloc_plugin_allocator* type = nullptr;
  void* state = nullptr;  // nullptr once destroyed
};

void Hello(const std::vector<ftalloc_plugin_allocator>& allocators, Message& reply) {
  reply.Put(static_cast<std::int32_t>(allocators.size()));
  for (const ftalloc_plugin_allocator& a : allocators) {
    reply.PutString(a.name);
    reply.PutString(a.summary != nullptr ? a.summary : "");
    reply.Put(a.traits);
  }
}

// kAllocate: the instance's answer to the problem; a request that cannot be read is answered
// as a numerical failure, which the proxy's host reports.
void Allocate(Instance* instance, Message& request, Message& reply) {
  ReceivedProblem received;
  ftalloc_plugin_result result{};
  std::vector<double> u;
  std::int32_t status = FTALLOC_NUMERICAL_FAILURE;
  if (instance != nullptr && GetProblem(request, &received)) {
    u.assign(static_cast<std::size_t>(received.problem.actuators), 0.0);
    status = instance->type->allocate(instance->state, &received.problem, u.data(), &result);
  } else {
    std::strncpy(result.message, "remote: a malformed request", sizeof result.message - 1);
  }
  reply.Put(status);
  reply.Put(static_cast<std::int32_t>(result.iterations));
  reply.PutBytes(result.message, sizeof result.message);
  reply.Put(static_cast<std::int32_t>(u.size()));
  reply.PutDoubles(u.data(), static_cast<int>(u.size()));
}

}  // namespace

void ServePluginAllocators(const std::vector<ftalloc_plugin_allocator>& allocators, int in_fd, int out_fd) {
  std::vector<Instance> instances;
  Message request;
  while (request.Receive(in_fd)) {
    Op op{};
    std::int32_t index = -1;
    if (!request.Get(&op) || !request.Get(&index)) return;
    const bool live = index >= 0 && static_cast<std::size_t>(index) < instances.size() &&
                      instances[static_cast<std::size_t>(index)].state != nullptr;
    Instance* instance = live ? &instances[static_cast<std::size_t>(index)] : nullptr;
    Message reply;
    switch (op) {
      case Op::kHello: Hello(allocators, reply); break;
      case Op::kCreate: {
        std::int32_t created = -1;
        if (index >= 0 && static_cast<std::size_t>(index) < allocators.size()) {
          const ftalloc_plugin_allocator& type = allocators[static_cast<std::size_t>(index)];
          if (void* state = type.create(type.context)) {
            instances.push_back({&type, state});
            created = static_cast<std::int32_t>(instances.size() - 1);
          }
        }
        reply.Put(created);
        break;
      }
      case Op::kAllocate: Allocate(instance, request, reply); break;
      case Op::kReset:
        if (instance != nullptr && instance->type->reset != nullptr) instance->type->reset(instance->state);
        reply.Put(std::int32_t{0});
        break;
      case Op::kDestroy:
        if (instance != nullptr) {
          instance->type->destroy(instance->state);
          instance->state = nullptr;
        }
        reply.Put(std::int32_t{0});
        break;
      default: return;
    }
    if (!reply.Send(out_fd)) return;
  }
}

}  // namespace ftalloc::remote
