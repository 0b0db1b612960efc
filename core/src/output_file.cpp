#include "folio/output_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "folio/error.h"

namespace folio {

namespace fs = std::filesystem;

void write_output(const std::string& path, const std::function<void(const std::string& target)>& write) {
    if (path.empty()) throw Error("cannot write an output with an empty name");
    const fs::path p(path);
    const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
        throw Error(path + ": cannot write: no such directory '" + dir.string() + "'");
    const fs::file_status st = fs::status(p, ec);
    if (fs::is_directory(st)) throw Error(path + ": cannot write: it is a directory");
    if (fs::exists(st) && !fs::is_regular_file(st)) {  // a device or a pipe: in place
        write(path);
        return;
    }
    const std::string tmp = path + ".tmp";
    try {
        write(tmp);
    } catch (...) {
        fs::remove(tmp, ec);
        throw;
    }
    fs::rename(tmp, p, ec);
    if (ec) {
        std::error_code ignored;
        fs::remove(tmp, ignored);
        throw Error(path + ": cannot move the finished file into place (" + ec.message() + ")");
    }
}

void write_output_bytes(const std::string& path, const void* data, size_t size) {
    write_output(path, [&](const std::string& target) {
        std::FILE* f = std::fopen(target.c_str(), "wb");
        if (!f) throw Error(path + ": cannot write: " + std::strerror(errno));
        const size_t written = size ? std::fwrite(data, 1, size, f) : 0;
        int error = written == size ? 0 : errno;
        if (std::fflush(f) != 0 && !error) error = errno;
        if (std::fclose(f) != 0 && !error) error = errno;
        if (written != size || error)
            throw Error(path + ": cannot write: " + std::strerror(error ? error : EIO));
    });
}

}  // namespace folio
