// The next definition of a symbol after the program's own (dlsym RTLD_NEXT): what the
// TSan annotations of this folder forward to after interposing a library's function.
#ifndef CMAPS_TOOLS_TSAN_REAL_SYMBOL_H_
#define CMAPS_TOOLS_TSAN_REAL_SYMBOL_H_

#include <dlfcn.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "absl/base/options.h"

namespace cmaps::tsan {

#define CMAPS_TSAN_STRINGIFY_(x) #x
#define CMAPS_TSAN_STRINGIFY(x) CMAPS_TSAN_STRINGIFY_(x)

// "absl::<inline namespace>" as the Itanium ABI mangles it inside a name (e.g.
// "4absl7debian3"): Abseil's symbols carry the namespace the library was built with.
inline std::string MangledAbsl() {
  const std::string ns = CMAPS_TSAN_STRINGIFY(ABSL_OPTION_INLINE_NAMESPACE_NAME);
  return "4absl" + std::to_string(ns.size()) + ns;
}

// Aborts with the name when no library defines it (a library version these annotations
// were not written for).
template <typename Function>
Function RealSymbol(const std::string& name) {
  void* symbol = dlsym(RTLD_NEXT, name.c_str());
  if (symbol == nullptr) {
    std::fprintf(stderr, "cmaps tsan annotations: %s not found\n", name.c_str());
    std::abort();
  }
  return reinterpret_cast<Function>(symbol);
}

}  // namespace cmaps::tsan

#endif  // CMAPS_TOOLS_TSAN_REAL_SYMBOL_H_
