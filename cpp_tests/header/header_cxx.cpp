// graspforce.hpp compiles on its own (first include) and twice, and brings graspforce.h, which
// also survives a second include after it; as C++17.
#include "graspforce.hpp"
#include "graspforce.hpp"
#include "graspforce.h"

#include <cstring>

int main() {
  const GfStatus status = GF_OK;
  static_assert(sizeof(GfStatus) == sizeof(uint32_t), "GfStatus is a 32-bit value in C++ too");
  return (status == GF_OK && std::strcmp(gf_version(), GF_VERSION) == 0) ? 0 : 1;
}
