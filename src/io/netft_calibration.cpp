#include "fuzzy_walker/io/netft_calibration.h"

#include <curl/curl.h>
#include <tinyxml2.h>

#include <cmath>
#include <cstdlib>

namespace fuzzy_walker {
namespace io {
namespace {
size_t append(char* data, size_t size, size_t n, void* user) {
  static_cast<std::string*>(user)->append(data, size * n);
  return size * n;
}

bool readPositive(const tinyxml2::XMLElement* root, const char* name, double* out, std::string* error) {
  const tinyxml2::XMLElement* e = root->FirstChildElement(name);
  if (!e || !e->GetText()) {
    *error = std::string("calibration XML has no <") + name + "> element";
    return false;
  }
  char* end = nullptr;
  const double v = std::strtod(e->GetText(), &end);
  if (end == e->GetText() || !std::isfinite(v) || v <= 0.0) {
    *error = std::string("calibration XML <") + name + "> is not a positive number: '" + e->GetText() + "'";
    return false;
  }
  *out = v;
  return true;
}
}  // namespace

bool parseNetFtCalibration(const std::string& xml, NetFtCalibration* out, std::string* error) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS) {
    *error = std::string("calibration XML does not parse: ") + doc.ErrorStr();
    return false;
  }
  const tinyxml2::XMLElement* root = doc.FirstChildElement("netftCalibration");
  if (!root) {
    *error = "calibration XML has no <netftCalibration> root";
    return false;
  }
  NetFtCalibration c;
  if (!readPositive(root, "calcpf", &c.counts_per_force, error) || !readPositive(root, "calcpt", &c.counts_per_torque, error))
    return false;
  *out = c;
  return true;
}

bool fetchNetFtCalibration(const std::string& url, double timeout_s, NetFtCalibration* out, std::string* error) {
  CURL* curl = curl_easy_init();
  if (!curl) {
    *error = "libcurl did not initialise";
    return false;
  }
  std::string body;
  curl_easy_setopt(curl, CURLOPT_URL, url.c_str());
  curl_easy_setopt(curl, CURLOPT_WRITEFUNCTION, append);
  curl_easy_setopt(curl, CURLOPT_WRITEDATA, &body);
  curl_easy_setopt(curl, CURLOPT_TIMEOUT_MS, static_cast<long>(timeout_s * 1000));
  curl_easy_setopt(curl, CURLOPT_NOSIGNAL, 1L);
  curl_easy_setopt(curl, CURLOPT_FAILONERROR, 1L);
  const CURLcode rc = curl_easy_perform(curl);
  curl_easy_cleanup(curl);
  if (rc != CURLE_OK) {
    *error = "GET " + url + " failed: " + curl_easy_strerror(rc);
    return false;
  }
  return parseNetFtCalibration(body, out, error);
}

}  // namespace io
}  // namespace fuzzy_walker
