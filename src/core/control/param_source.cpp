#include "fuzzy_walker/core/control/param_source.h"

namespace fuzzy_walker {
namespace core {

ParamReader& ParamReader::take(const std::string& key, bool found) {
  if (ok_ && !found) {
    ok_ = false;
    if (why_) *why_ = "missing parameter " + key;
  }
  return *this;
}

}  // namespace core
}  // namespace fuzzy_walker
