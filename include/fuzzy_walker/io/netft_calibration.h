#pragma once
// Counts-per-unit from the sensor's calibration XML (http://<ip>/netftcalapi.xml), fetched with libcurl and
// parsed with tinyxml2. ROS-free.
#include <string>

namespace fuzzy_walker {
namespace io {

struct NetFtCalibration {
  double counts_per_force{0.0};   // calcpf
  double counts_per_torque{0.0};  // calcpt
};

/// Parses the XML text. False with a message naming the missing or invalid element.
bool parseNetFtCalibration(const std::string& xml, NetFtCalibration* out, std::string* error);
/// GETs `url` (timeout in seconds) and parses it. False with a message on an HTTP or parse failure.
bool fetchNetFtCalibration(const std::string& url, double timeout_s, NetFtCalibration* out, std::string* error);

}  // namespace io
}  // namespace fuzzy_walker
