/* graspforce.h first (self-contained) and twice (include guard); compiled by tests/c_api.rs as
 * C99 and as C++17. Valid in both languages. */
#include "graspforce.h"
#include "graspforce.h"

int main(void) {
  GfOptions options = gf_options_default();
  return options.pyramid_faces == 12 && gf_status_string(GF_OK) != 0 ? 0 : 1;
}
