#include "systems/framework/abstract_value.h"

#include <cxxabi.h>

#include <cstdlib>
#include <stdexcept>

namespace palpate {

std::string DemangledTypeName(const std::type_info& info) {
  int status = 0;
  char* name = abi::__cxa_demangle(info.name(), nullptr, nullptr, &status);
  std::string result = (status == 0 && name) ? name : info.name();
  std::free(name);
  return result;
}

void ThrowAbstractTypeMismatch(const std::string& expected, const std::string& actual) {
  throw std::logic_error("abstract value type mismatch: expected " + expected + ", got " + actual);
}

}  // namespace palpate
