#pragma once
// A dynamic_reconfigure config as the core's ParamSource (core/control/param_source.h): a steering law or the
// controller reads its keys from the nodelet's live configuration by name, in the cfg's units. The keys and types
// are the generated config's own (__getParamDescriptions__), so a key the cfg lacks is reported missing, never
// read as a default.
#include <boost/any.hpp>
#include <string>

#include "fuzzy_walker/core/control/param_source.h"

namespace fuzzy_walker {

template <class Config>
class ConfigParams : public core::ParamSource {
 public:
  explicit ConfigParams(const Config& config) : config_(config) {}
  bool getDouble(const std::string& key, double* v) const override { return get(key, "double", v); }
  bool getInt(const std::string& key, int* v) const override { return get(key, "int", v); }
  bool getBool(const std::string& key, bool* v) const override { return get(key, "bool", v); }
  bool getString(const std::string& key, std::string* v) const override { return get(key, "str", v); }

 private:
  template <class T>
  bool get(const std::string& key, const char* type, T* v) const {
    for (const auto& d : Config::__getParamDescriptions__()) {
      if (d->name != key) continue;
      if (d->type != type) return false;
      boost::any value;
      d->getValue(config_, value);
      const T* typed = boost::any_cast<T>(&value);
      if (!typed) return false;
      *v = *typed;
      return true;
    }
    return false;
  }
  const Config& config_;
};

}  // namespace fuzzy_walker
