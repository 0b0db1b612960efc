#pragma once
// Writing an output file so that a failure never leaves a partial file under its name and always
// says why: every folio-* tool writes its tables, reports, images and CSVs through this.
//  - The parent directory must exist ("no such directory"), the name must not be a directory.
//  - A regular file (or a new name) is written to a temporary name beside it and renamed into
//    place only when every byte was written and flushed; on any failure the temporary is removed
//    and an existing file of that name is left as it was.
//  - A name that is not a regular file (a device such as /dev/null or /dev/full, a pipe) is
//    written in place, since it cannot be replaced; a failed write is still an error.
// Errors name the path and the system's reason, e.g. "out/t.gbrdf: cannot write: No space left
// on device".
#include <cstddef>
#include <functional>
#include <string>

namespace folio {

/// Calls write(target) with the name to write to (a temporary beside `path`, or `path` itself
/// for a device), then moves it into place. `write` throws folio::Error on failure.
void write_output(const std::string& path, const std::function<void(const std::string& target)>& write);

/// The bytes of an output, written through write_output.
void write_output_bytes(const std::string& path, const void* data, size_t size);
inline void write_output_text(const std::string& path, const std::string& text) {
    write_output_bytes(path, text.data(), text.size());
}

}  // namespace folio
