// A vehicle small enough to compute its margins by hand: axes X and N, three thrusters.
//   port      at y = −1 pushing +x: column (X, N) = (1,  1), u ∈ [−1, 2] N
//   starboard at y = +1 pushing +x: column (X, N) = (1, −1), u ∈ [−1, 2] N
//   bow       at x = +1 pushing +y: column (X, N) = (0,  1), u ∈ [−1, 1] N
// so B = [[1, 1, 0], [1, −1, 1]].
#pragma once

inline const char* kTinyVehicleJson = R"({
  "name": "tiny",
  "sources": ["hand-made for the margin tests"],
  "axes": ["X", "N"],
  "actuators": [
    {"name": "port", "type": "thruster", "position": [0, -1, 0], "direction": [1, 0, 0], "lower": -1, "upper": 2},
    {"name": "starboard", "type": "thruster", "position": [0, 1, 0], "direction": [1, 0, 0], "lower": -1, "upper": 2},
    {"name": "bow", "type": "thruster", "position": [1, 0, 0], "direction": [0, 1, 0], "lower": -1, "upper": 1}
  ],
  "fault_cases": [
    {"name": "port failed", "health": {"port": {"effectiveness": 0.0}}},
    {"name": "bow stuck at 0.5", "health": {"bow": {"stuck": 0.5}}}
  ]
})";
