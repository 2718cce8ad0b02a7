#include "remote_protocol.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace ftalloc::remote {

bool WriteAll(int fd, const void* data, std::size_t size) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  while (size > 0) {
    const ssize_t written = write(fd, bytes, size);
    if (written < 0 && errno == EINTR) continue;
    if (written <= 0) return false;
    bytes += written;
    size -= static_cast<std::size_t>(written);
  }
  return true;
}

bool ReadAll(int fd, void* data, std::size_t size) {
  auto* bytes = static_cast<unsigned char*>(data);
  while (size > 0) {
    const ssize_t got = read(fd, bytes, size);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) return false;
    bytes += got;
    size -= static_cast<std::size_t>(got);
  }
  return true;
}

void Message::PutBytes(const void* data, std::size_t size) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  bytes_.insert(bytes_.end(), bytes, bytes + size);
}

void Message::PutString(const std::string& text) {
  Put(static_cast<std::uint32_t>(text.size()));
  PutBytes(text.data(), text.size());
}

bool Message::Send(int fd) const {
  const auto size = static_cast<std::uint64_t>(bytes_.size());
  return WriteAll(fd, &size, sizeof size) && WriteAll(fd, bytes_.data(), bytes_.size());
}

bool Message::Receive(int fd) {
  std::uint64_t size = 0;
  if (!ReadAll(fd, &size, sizeof size) || size > (std::uint64_t{1} << 30)) return false;
  bytes_.resize(static_cast<std::size_t>(size));
  read_ = 0;
  return ReadAll(fd, bytes_.data(), bytes_.size());
}

bool Message::GetBytes(void* data, std::size_t size) {
  if (bytes_.size() - read_ < size) return false;
  std::memcpy(data, bytes_.data() + read_, size);
  read_ += size;
  return true;
}

bool Message::GetString(std::string* text) {
  std::uint32_t size = 0;
  if (!Get(&size) || bytes_.size() - read_ < size) return false;
  text->assign(reinterpret_cast<const char*>(bytes_.data() + read_), size);
  read_ += size;
  return true;
}

bool Message::GetDoubles(std::vector<double>* values, int count) {
  values->resize(static_cast<std::size_t>(count));
  return GetBytes(values->data(), sizeof(double) * values->size());
}

void PutProblem(Message& message, const ftalloc_plugin_problem& p) {
  message.Put(p.axes);
  message.Put(p.actuators);
  message.Put(p.gamma);
  message.PutDoubles(p.B, p.axes * p.actuators);
  message.PutDoubles(p.tau, p.axes);
  for (const double* v : {p.lower, p.upper, p.preferred, p.inverse_weight}) message.PutDoubles(v, p.actuators);
  message.PutDoubles(p.demand_weight, p.axes);
  message.PutDoubles(p.axis_force_scale, p.axes);
  message.PutBytes(p.free, static_cast<std::size_t>(p.actuators));
}

bool GetProblem(Message& message, ReceivedProblem* out) {
  ftalloc_plugin_problem& p = out->problem;
  if (!message.Get(&p.axes) || !message.Get(&p.actuators) || !message.Get(&p.gamma)) return false;
  if (p.axes < 1 || p.actuators < 1 || p.axes > 4096 || p.actuators > 4096) return false;
  const int m = p.axes, n = p.actuators;
  out->free.resize(static_cast<std::size_t>(n));
  const bool read = message.GetDoubles(&out->B, m * n) && message.GetDoubles(&out->tau, m) &&
                    message.GetDoubles(&out->lower, n) && message.GetDoubles(&out->upper, n) &&
                    message.GetDoubles(&out->preferred, n) && message.GetDoubles(&out->inverse_weight, n) &&
                    message.GetDoubles(&out->demand_weight, m) && message.GetDoubles(&out->axis_force_scale, m) &&
                    message.GetBytes(out->free.data(), out->free.size());
  if (!read) return false;
  p.B = out->B.data();
  p.tau = out->tau.data();
  p.lower = out->lower.data();
  p.upper = out->upper.data();
  p.preferred = out->preferred.data();
  p.inverse_weight = out->inverse_weight.data();
  p.demand_weight = out->demand_weight.data();
  p.axis_force_scale = out->axis_force_scale.data();
  p.free = out->free.data();
  return true;
}

}  // namespace ftalloc::remote
