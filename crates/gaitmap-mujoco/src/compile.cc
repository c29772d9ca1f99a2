// The one C++ frame of gaitmap's MuJoCo layer: mj_loadXML is C++ and can throw (the
// compiler's containers throw std::bad_alloc, e.g. for `<size nkey="100000000"/>`), and a
// C++ exception must never unwind into Rust, which aborts on foreign exceptions. See
// shim.h.
#include <exception>
#include <new>
#include <stdio.h>

#include "shim.h"

static void gm_copy_cc(char* dst, int dst_sz, const char* src) {
  if (dst == nullptr || dst_sz <= 0) return;
  snprintf(dst, (size_t)dst_sz, "%s", src);
}

extern "C" int gm_compile_xml(const char* name, const mjVFS* vfs, mjModel** out, char* err,
                              int err_sz) {
  *out = nullptr;
  try {
    *out = mj_loadXML(name, vfs, err, err_sz);
  } catch (const std::bad_alloc&) {
    gm_copy_cc(err, err_sz,
               "out of memory while compiling: the model asks for more memory than this "
               "machine gives (look at <size> and the counts of elements)");
  } catch (const std::exception& e) {
    char msg[512];
    snprintf(msg, sizeof msg, "the compiler failed: %s", e.what());
    gm_copy_cc(err, err_sz, msg);
  } catch (...) {
    gm_copy_cc(err, err_sz, "the compiler failed with an unknown exception");
  }
  return *out == nullptr ? 1 : 0;
}
