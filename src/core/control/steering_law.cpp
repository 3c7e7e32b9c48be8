#include "fuzzy_walker/core/control/steering_law.h"

#include <map>
#include <mutex>

namespace fuzzy_walker {
namespace core {
namespace {
// Filled by the laws' static registrations while the library loads, read by the nodelets afterwards; the lock
// covers a plugin that registers a law later.
struct Registry {
  std::mutex mutex;
  std::map<std::string, SteeringLawFactory> factories;
};
Registry& registry() {
  static Registry r;
  return r;
}
}  // namespace

bool registerSteeringLaw(const std::string& name, SteeringLawFactory factory) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  if (name.empty() || !factory || r.factories.count(name)) return false;
  r.factories[name] = std::move(factory);
  return true;
}

std::unique_ptr<SteeringLaw> makeSteeringLaw(const std::string& name, const SteeringContext& context) {
  Registry& r = registry();
  SteeringLawFactory f;
  {
    std::lock_guard<std::mutex> lock(r.mutex);
    const auto it = r.factories.find(name);
    if (it == r.factories.end()) return nullptr;
    f = it->second;
  }
  return f(context);
}

std::vector<std::string> steeringLawNames() {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<std::string> names;
  for (const auto& kv : r.factories) names.push_back(kv.first);
  return names;
}

}  // namespace core
}  // namespace fuzzy_walker
