#pragma once
// Checked invariants (the pattern of pbrt-v4's CHECK / DCHECK): a violated invariant is a bug in
// Folio, reported with its expression and place, never hidden.
//   FOLIO_CHECK(cond)   always on: cheap checks that guard against silent corruption.
//   FOLIO_DCHECK(cond)  on in Debug and the sanitizer build (NDEBUG unset), compiled out in
//                       Release, where the code after it keeps public results finite.
#include <cstdio>
#include <cstdlib>

namespace folio::detail {

[[noreturn]] inline void check_failed(const char* expression, const char* file, int line) {
    std::fprintf(stderr, "folio: internal check failed: %s (%s:%d)\n", expression, file, line);
    std::abort();
}

}  // namespace folio::detail

#define FOLIO_CHECK(cond)                                                                                    \
    ((cond) ? static_cast<void>(0) : ::folio::detail::check_failed(#cond, __FILE__, __LINE__))
#ifdef NDEBUG
#define FOLIO_DCHECK(cond) static_cast<void>(sizeof(cond))
#else
#define FOLIO_DCHECK(cond) FOLIO_CHECK(cond)
#endif
