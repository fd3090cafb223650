#include "output/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace spbpm {

namespace {

// Without fsync a crash soon after the rename may publish an empty file.
void syncToDisk(const std::string& path) {
    int fd = ::open(path.c_str(), O_RDONLY);
    if (fd < 0 || ::fsync(fd) != 0) {
        std::string reason = std::strerror(errno);
        if (fd >= 0) ::close(fd);
        throw std::runtime_error("cannot write '" + path + "': " + reason);
    }
    ::close(fd);
}

}  // namespace

void writeFileAtomically(const std::string& path,
                         const std::function<void(const std::string& tmpPath)>& write) {
    const std::string tmpPath = path + ".tmp." + std::to_string(::getpid());
    try {
        write(tmpPath);
        syncToDisk(tmpPath);
        std::error_code ec;
        std::filesystem::rename(tmpPath, path, ec);
        if (ec) throw std::runtime_error("cannot write '" + path + "': " + ec.message());
    } catch (...) {
        std::error_code ignored;
        std::filesystem::remove(tmpPath, ignored);
        throw;
    }
}

}  // namespace spbpm
