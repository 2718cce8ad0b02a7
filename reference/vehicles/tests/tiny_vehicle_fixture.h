// The tiny vehicle of tiny_vehicle.h, parsed, for tests that link ftalloc::reference.
#pragma once

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "ftalloc/reference/vehicle_json.h"
#include "tiny_vehicle.h"

namespace ftalloc::reference {

// A parse error fails the calling test.
inline Vehicle TinyVehicle() {
  Vehicle v;
  std::string error;
  EXPECT_TRUE(ParseVehicle(nlohmann::json::parse(kTinyVehicleJson), "tiny", &v, &error)) << error;
  return v;
}

}  // namespace ftalloc::reference
