/* The header compiles on its own (first include) and twice (include guard), as C99 and C11. */
#include "graspforce.h"
#include "graspforce.h"

#include <stddef.h>
#include <string.h>

#if __STDC_VERSION__ >= 201112L
/* The layout python/graspforce/_capi.py mirrors with ctypes (x86-64 and aarch64 System V). */
_Static_assert(sizeof(GfContact) == 80, "GfContact layout");
_Static_assert(sizeof(GfOptions) == 56 && offsetof(GfOptions, step_size) == 16 &&
                   offsetof(GfOptions, max_iterations) == 32 && offsetof(GfOptions, max_normal_force) == 48,
               "GfOptions layout");
_Static_assert(sizeof(GfReport) == 56 && offsetof(GfReport, force_norm) == 8 &&
                   offsetof(GfReport, active_constraints) == 48,
               "GfReport layout");
#endif

int main(void) {
  GfOptions options = gf_options_default();
  GfStatus status = GF_OK;
  (void)options;
  return (status == GF_OK && strcmp(gf_version(), GF_VERSION) == 0) ? 0 : 1;
}
