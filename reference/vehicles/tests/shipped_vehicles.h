// The vehicles shipped in data/vehicles, loaded for tests.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "ftalloc/reference/vehicle_json.h"

namespace ftalloc::reference {

// data/vehicles/<name>.json; a load error fails the calling test.
inline Vehicle LoadShippedVehicle(const std::string& name) {
  Vehicle v;
  std::string error;
  EXPECT_TRUE(LoadVehicle(std::string(FTALLOC_DATA_DIR) + "/vehicles/" + name + ".json", &v, &error)) << error;
  return v;
}

}  // namespace ftalloc::reference
