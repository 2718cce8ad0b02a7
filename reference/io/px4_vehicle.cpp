// PX4 control-allocation parameters → a vehicle file of rotors and control surfaces.
#include <Eigen/Core>
#include <cfloat>
#include <cmath>
#include <filesystem>
#include <regex>
#include <sstream>

#include "ftalloc/reference/px4_params.h"
#include "ftalloc/reference/vehicle_json.h"

namespace ftalloc::reference {
namespace {

using nlohmann::json;

constexpr int kMaxRotors = 12;   // PX4's NUM_ROTORS_MAX (8 in older releases)
constexpr int kMaxSurfaces = 8;  // PX4's control surfaces MAX_COUNT

enum Airframe { kMultirotor = 0, kFixedWing = 1, kStandardVtol = 2 };

// CA_AIRFRAME's values in PX4's control_allocator module.yaml.
std::string AirframeName(int value) {
  static const char* const kNames[] = {"multirotor",     "fixed-wing",         "standard VTOL",
                                       "tiltrotor VTOL", "tailsitter VTOL",    "rover (Ackermann)",
                                       "rover (differential)", "motors (6DOF)", "multirotor with tilt",
                                       "custom"};
  return value >= 0 && value < 10 ? kNames[value] : "not a CA_AIRFRAME value";
}

// CA_SV_CSn_TYPE 1-12; flaps (9, 10) and airbrakes (11) carry no torque in PX4.
const char* SurfaceTypeName(int type) {
  static const char* const kNames[] = {"left-aileron", "right-aileron",  "elevator",  "rudder",
                                       "left-elevon",  "right-elevon",   "left-v-tail", "right-v-tail",
                                       "left-flap",    "right-flap",     "airbrakes", "custom"};
  return kNames[type - 1];
}

std::string Number(double value) {
  std::ostringstream text;
  text.precision(12);
  text << value;
  return text.str();
}

// Reads parameters with PX4's defaults, remembering which defaults were taken.
class Px4Lookup {
 public:
  Px4Lookup(const Px4Parameters& parameters, const std::string& source) : parameters_(parameters), source_(source) {}

  const Px4Parameter* Find(const std::string& name) const {
    const auto it = parameters_.find(name);
    return it == parameters_.end() ? nullptr : &it->second;
  }
  // CA_ROTOR<index>_<field> etc.: `pattern` has an 'n' where the index goes ("CA_ROTORn_CT").
  double Get(const std::string& pattern, int index, double px4_default) {
    const std::string name = Name(pattern, index);
    if (const Px4Parameter* p = Find(name)) return p->value;
    defaults_[pattern].first = px4_default;
    defaults_[pattern].second.push_back(index);
    return px4_default;
  }
  static std::string Name(const std::string& pattern, int index) {
    const auto n = pattern.find('n');
    return pattern.substr(0, n) + std::to_string(index) + pattern.substr(n + 1);
  }
  // "<source>:<line>: " for a parameter set in the file, "<source>: " otherwise.
  std::string Where(const std::string& name) const {
    std::string where = source_;
    if (const Px4Parameter* p = Find(name)) where.append(":").append(std::to_string(p->line));
    return where + ": ";
  }
  // One note per parameter kind defaulted: "CA_ROTORn_CT not set for n = 0, 1: PX4's default 6.5".
  std::vector<std::string> DefaultNotes() const {
    std::vector<std::string> notes;
    for (const auto& [pattern, taken] : defaults_) {
      std::string indices;
      for (int index : taken.second) indices += (indices.empty() ? "" : ", ") + std::to_string(index);
      notes.push_back(pattern + " not set for n = " + indices + ": PX4's default " + Number(taken.first));
    }
    return notes;
  }

 private:
  const Px4Parameters& parameters_;
  const std::string& source_;
  std::map<std::string, std::pair<double, std::vector<int>>> defaults_;
};

// A count parameter in [0, max]; `needed`: a missing or zero count is an error.
bool ReadCount(const Px4Lookup& lookup, const std::string& name, int max, bool needed, const std::string& why,
               int* count, std::string* error) {
  const Px4Parameter* p = lookup.Find(name);
  *count = p ? static_cast<int>(p->value) : 0;
  if (p && (p->value < 0 || p->value > max)) {
    *error = lookup.Where(name) + name + " " + Number(p->value) + ": PX4 allows 0 to " + std::to_string(max);
    return false;
  }
  if (needed && *count == 0) {
    *error = lookup.Where(name) + name + (p ? " is 0" : ": not set (PX4's default is 0)") + "; " + why;
    return false;
  }
  return true;
}

bool AddRotor(Px4Lookup& lookup, int airframe, int i, json* actuators, std::vector<std::string>* notes,
              std::string* error) {
  const auto name = [&](const char* pattern) { return Px4Lookup::Name(pattern, i); };
  const double px = lookup.Get("CA_ROTORn_PX", i, 0.0), py = lookup.Get("CA_ROTORn_PY", i, 0.0),
               pz = lookup.Get("CA_ROTORn_PZ", i, 0.0);
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  // PX4's fixed-wing rotors point forward
  if (airframe != kFixedWing) {
    axis << lookup.Get("CA_ROTORn_AX", i, 0.0), lookup.Get("CA_ROTORn_AY", i, 0.0),
        lookup.Get("CA_ROTORn_AZ", i, -1.0);
  }
  if (!(axis.norm() > FLT_EPSILON)) {  // PX4 drops such a rotor silently
    const char* last = lookup.Find(name("CA_ROTORn_AZ")) ? "CA_ROTORn_AZ"
                       : lookup.Find(name("CA_ROTORn_AY")) ? "CA_ROTORn_AY" : "CA_ROTORn_AX";
    *error = lookup.Where(name(last)) + name("CA_ROTORn_AX") + "/AY/AZ: rotor " + std::to_string(i) +
             "'s thrust axis is zero";
    return false;
  }
  const double ct = lookup.Get("CA_ROTORn_CT", i, 6.5);
  if (!(ct > 0.0)) {
    *error = lookup.Where(name("CA_ROTORn_CT")) + name("CA_ROTORn_CT") + " " + Number(ct) +
             ": the thrust coefficient must be > 0 (PX4 drops a rotor with CT = 0)";
    return false;
  }
  double km = lookup.Get("CA_ROTORn_KM", i, 0.05);
  const Eigen::Vector3d a = axis.normalized();
  const bool upwards = std::abs(a.x()) < 0.1 && std::abs(a.y()) < 0.1 && a.z() < -0.5;
  const std::string motor = std::string("m").append(std::to_string(i + 1));
  if (airframe == kFixedWing || (airframe == kStandardVtol && !upwards)) {
    if (km != 0.0) {
      notes->push_back(motor + " (CA_ROTOR" + std::to_string(i) + "): KM " + Number(km) + " taken as 0, as PX4's " +
                       (airframe == kFixedWing ? "fixed-wing allocation does for every rotor"
                                               : "standard VTOL allocation does for a rotor not pointing up"));
    }
    km = 0.0;
  }
  actuators->push_back({{"name", motor},           {"type", "rotor"},
                        {"position", {px, py, pz}}, {"axis", {axis.x(), axis.y(), axis.z()}},
                        {"thrust_coefficient", ct}, {"moment_coefficient", km},
                        {"lower", 0},               {"upper", 1}});
  return true;
}

bool AddSurface(Px4Lookup& lookup, int i, json* actuators, std::vector<std::string>* notes, std::string* error) {
  const std::string type_name = Px4Lookup::Name("CA_SV_CSn_TYPE", i);
  const int type = static_cast<int>(lookup.Get("CA_SV_CSn_TYPE", i, 1.0));
  if (type < 1 || type > 12) {
    *error = lookup.Where(type_name) + type_name + " " + std::to_string(type) +
             " is not a PX4 control surface type (1-12)";
    return false;
  }
  const std::string name = std::string("cs").append(std::to_string(i + 1)) + "-" + SurfaceTypeName(type);
  if (type >= 9 && type <= 11) {
    notes->push_back(name + " (CA_SV_CS" + std::to_string(i) +
                     ") left out: PX4 gives flaps and airbrakes no torque in the allocation");
    return true;
  }
  const double roll = lookup.Get("CA_SV_CSn_TRQ_R", i, 0.0), pitch = lookup.Get("CA_SV_CSn_TRQ_P", i, 0.0),
               yaw = lookup.Get("CA_SV_CSn_TRQ_Y", i, 0.0);
  actuators->push_back({{"name", name}, {"type", "control_surface"}, {"torque", {roll, pitch, yaw}},
                        {"lower", -1},  {"upper", 1}});
  return true;
}

// Script lines for an index at or beyond the count are likely mistakes: warn. A QGC export
// lists every instance, so its unused ones are expected and pass silently.
void WarnBeyondCount(const Px4Parameters& parameters, const std::string& source, int rotors, int surfaces,
                     std::vector<std::string>* warnings) {
  static const std::regex kIndexed("CA_(ROTOR|SV_CS)([0-9]+)_.*");
  if (!warnings) return;
  for (const auto& [name, p] : parameters) {
    std::smatch match;
    if (!p.from_script || !std::regex_match(name, match, kIndexed)) continue;
    const bool rotor = match[1] == "ROTOR";
    const int count = rotor ? rotors : surfaces;
    if (std::stoi(match[2]) < count) continue;
    warnings->push_back(source + ":" + std::to_string(p.line) + ": " + name + ": index " + match[2].str() +
                        " is beyond " + (rotor ? "CA_ROTOR_COUNT " : "CA_SV_CS_COUNT ") + std::to_string(count) +
                        "; ignored");
  }
}

// The axes some actuator reaches, in X Y Z K M N order (found through the loader's B).
bool ReachedAxes(const json& vehicle, const std::string& source, std::vector<std::string>* axes,
                 std::string* error) {
  json all = vehicle;
  all["axes"] = {"X", "Y", "Z", "K", "M", "N"};
  Vehicle loaded;
  if (!ParseVehicle(all, source, &loaded, error)) return false;
  const Eigen::MatrixXd B = loaded.Effectiveness();
  const double scale = B.cwiseAbs().maxCoeff();
  for (int row = 0; row < 6; ++row) {
    if (B.row(row).cwiseAbs().maxCoeff() > 1e-12 * scale) axes->push_back(all["axes"][row]);
  }
  if (axes->empty()) {
    *error = source + ": every actuator's column is zero (control surfaces with TRQ_R, TRQ_P and TRQ_Y all 0?)";
    return false;
  }
  return true;
}

}  // namespace

bool VehicleFromPx4Parameters(const Px4Parameters& parameters, const Px4ImportOptions& options, json* vehicle,
                              std::string* error, std::vector<std::string>* warnings) {
  Px4Lookup lookup(parameters, options.source);
  const Px4Parameter* airframe_parameter = lookup.Find("CA_AIRFRAME");
  const int airframe = airframe_parameter ? static_cast<int>(airframe_parameter->value) : kMultirotor;
  if (airframe != kMultirotor && airframe != kFixedWing && airframe != kStandardVtol) {
    *error = lookup.Where("CA_AIRFRAME") + "CA_AIRFRAME " + std::to_string(airframe) + " (" +
             AirframeName(airframe) + ") is not supported: the importer reads 0 (multirotor), 1 (fixed-wing) "
             "and 2 (standard VTOL)";
    return false;
  }
  int rotors = 0, surfaces = 0;
  if (!ReadCount(lookup, "CA_ROTOR_COUNT", kMaxRotors, airframe != kFixedWing,
                 "a " + AirframeName(airframe) + " needs its rotors", &rotors, error) ||
      !ReadCount(lookup, "CA_SV_CS_COUNT", kMaxSurfaces, false, "", &surfaces, error)) {
    return false;
  }
  if (airframe == kMultirotor && surfaces > 0) {
    if (warnings) {
      warnings->push_back(lookup.Where("CA_SV_CS_COUNT") + "CA_SV_CS_COUNT " + std::to_string(surfaces) +
                          ": PX4's multirotor allocation has no control surfaces; ignored");
    }
    surfaces = 0;
  }
  WarnBeyondCount(parameters, options.source, rotors, surfaces, warnings);
  json actuators = json::array();
  std::vector<std::string> notes = {
      "Commands normalized as in PX4's allocation: rotor u in [0, 1] with thrust CT·u along the axis (PX4 applies "
      "its thrust curve THR_MDL_FAC after the allocation), control surface u in [-1, 1] with torque TRQ·u.",
      "PX4's rows [roll pitch yaw Fx Fy Fz] are ftalloc's [K M N X Y Z]: FRD body frame, moments about the origin "
      "of CA_ROTORn_P* (PX4's centre of gravity)."};
  if (airframe == kFixedWing) notes.push_back("CA_AIRFRAME 1: PX4 points every rotor along +x (AX/AY/AZ unused).");
  if (airframe == kStandardVtol) {
    notes.push_back("PX4 allocates the rotors (hover) and the control surfaces (forward flight) as two matrices; "
                    "here they are the columns of one B, the surfaces' torques as configured.");
  }
  for (int i = 0; i < rotors; ++i) {
    if (!AddRotor(lookup, airframe, i, &actuators, &notes, error)) return false;
  }
  for (int i = 0; i < surfaces; ++i) {
    if (!AddSurface(lookup, i, &actuators, &notes, error)) return false;
  }
  if (actuators.empty()) {
    *error = options.source + ": no actuators: CA_ROTOR_COUNT and CA_SV_CS_COUNT are 0";
    return false;
  }
  for (const std::string& note : lookup.DefaultNotes()) notes.push_back(note);
  const std::string file_name = std::filesystem::path(options.source).filename().string();
  json out = {{"name", options.name},
              {"description", "Imported from the PX4 parameters in " + file_name + ": CA_AIRFRAME " +
                                  std::to_string(airframe) + " (" + AirframeName(airframe) + "), " +
                                  std::to_string(rotors) + " rotors, " + std::to_string(surfaces) +
                                  " control surfaces."},
              {"sources",
               {file_name,
                "PX4 control allocation: the CA_ parameters and their defaults (src/modules/control_allocator/"
                "module.yaml), rotor column [CT·a; CT·(r × a) − CT·KM·a] (ActuatorEffectivenessRotors; "
                "docs.px4.io/main/en/concept/control_allocation.html)."}},
              {"notes", notes},
              {"actuators", actuators}};
  std::vector<std::string> axes;
  if (!ReachedAxes(out, options.source, &axes, error)) return false;
  out["axes"] = axes;
  *vehicle = std::move(out);
  return true;
}

bool VehicleFromPx4(const std::string& text, const Px4ImportOptions& options, json* vehicle, std::string* error,
                    std::vector<std::string>* warnings) {
  Px4Parameters parameters;
  return ReadPx4Parameters(text, options.source, &parameters, error, warnings) &&
         VehicleFromPx4Parameters(parameters, options, vehicle, error, warnings);
}

}  // namespace ftalloc::reference
