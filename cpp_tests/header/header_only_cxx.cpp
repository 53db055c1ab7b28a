// graspforce.h alone compiles as C++17 (its extern "C" block and typed enums).
#include "graspforce.h"

#include <cstring>

int main() { return std::strcmp(gf_version(), GF_VERSION) == 0 ? 0 : 1; }
