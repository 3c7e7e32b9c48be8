#pragma once
// Where a steering law (and the controller around it) reads its parameters: the controller's configuration, by
// the cfg's keys and in the cfg's units (FuzzyController.cfg, Admittance.cfg). ROS-free: the nodelet hands its
// dynamic_reconfigure config over through an adapter (ros/config_params.h), tests and tools a MapParams. A law
// reads only its own keys, so neither controller carries the other law's configuration.
#include <map>
#include <string>

namespace fuzzy_walker {
namespace core {

class ParamSource {
 public:
  virtual ~ParamSource() = default;
  /// False when `key` is absent or of another type (*value untouched).
  virtual bool getDouble(const std::string& key, double* value) const = 0;
  virtual bool getInt(const std::string& key, int* value) const = 0;
  virtual bool getBool(const std::string& key, bool* value) const = 0;
  virtual bool getString(const std::string& key, std::string* value) const = 0;
};

/// Reads `keys` in order into the fields they name; the first missing one is reported in *why.
/// (A helper for the laws' configure(): "missing parameter <key>" instead of a silent default.)
class ParamReader {
 public:
  ParamReader(const ParamSource& source, std::string* why) : source_(source), why_(why) {}
  ParamReader& get(const std::string& key, double* v) { return take(key, source_.getDouble(key, v)); }
  ParamReader& get(const std::string& key, int* v) { return take(key, source_.getInt(key, v)); }
  ParamReader& get(const std::string& key, bool* v) { return take(key, source_.getBool(key, v)); }
  ParamReader& get(const std::string& key, std::string* v) { return take(key, source_.getString(key, v)); }
  bool ok() const { return ok_; }

 private:
  ParamReader& take(const std::string& key, bool found);
  const ParamSource& source_;
  std::string* why_;
  bool ok_{true};
};

/// A ParamSource over plain maps (tests, tools, defaults).
class MapParams : public ParamSource {
 public:
  MapParams& set(const std::string& key, double v) { doubles_[key] = v; return *this; }
  MapParams& set(const std::string& key, int v) { ints_[key] = v; return *this; }
  MapParams& set(const std::string& key, bool v) { bools_[key] = v; return *this; }
  MapParams& set(const std::string& key, const std::string& v) { strings_[key] = v; return *this; }
  MapParams& set(const std::string& key, const char* v) { return set(key, std::string(v)); }
  bool getDouble(const std::string& key, double* value) const override { return find(doubles_, key, value); }
  bool getInt(const std::string& key, int* value) const override { return find(ints_, key, value); }
  bool getBool(const std::string& key, bool* value) const override { return find(bools_, key, value); }
  bool getString(const std::string& key, std::string* value) const override { return find(strings_, key, value); }

 private:
  template <class T>
  static bool find(const std::map<std::string, T>& m, const std::string& key, T* value) {
    const auto it = m.find(key);
    if (it == m.end()) return false;
    *value = it->second;
    return true;
  }
  std::map<std::string, double> doubles_;
  std::map<std::string, int> ints_;
  std::map<std::string, bool> bools_;
  std::map<std::string, std::string> strings_;
};

}  // namespace core
}  // namespace fuzzy_walker
