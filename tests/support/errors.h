#pragma once
// The message of the folio::Error that f throws, or "(no error)": for tests that check what a
// user would read.
#include <functional>
#include <string>

#include "folio/error.h"

namespace folio::test {

inline std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "(no error)";
}

}  // namespace folio::test
