#include "output/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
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

void renameDurably(const std::string& from, const std::string& to) {
    std::error_code ec;
    std::filesystem::rename(from, to, ec);
    if (ec) throw std::runtime_error("cannot write '" + to + "': " + ec.message());
    // The rename itself reaches the disk only with its folder.
    std::string folder = std::filesystem::path(to).parent_path().string();
    const int fd = ::open(folder.empty() ? "." : folder.c_str(), O_RDONLY | O_DIRECTORY);
    if (fd >= 0) {
        ::fsync(fd);
        ::close(fd);
    }
}

void writeFileAtomically(const std::string& path,
                         const std::function<void(const std::string& tmpPath)>& write) {
    const std::string tmpPath = path + ".tmp." + std::to_string(::getpid());
    try {
        write(tmpPath);
        syncToDisk(tmpPath);
        renameDurably(tmpPath, path);
    } catch (...) {
        std::error_code ignored;
        std::filesystem::remove(tmpPath, ignored);
        throw;
    }
}

std::optional<std::string> readFileText(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return std::nullopt;
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

void writeTextFileAtomically(const std::string& path, const std::string& text) {
    writeFileAtomically(path, [&](const std::string& tmp) {
        std::FILE* f = std::fopen(tmp.c_str(), "wb");
        if (!f) throw std::runtime_error("cannot write '" + path + "': " + std::strerror(errno));
        const bool written = std::fwrite(text.data(), 1, text.size(), f) == text.size();
        const int writeErrno = errno;
        if (std::fclose(f) != 0 || !written)
            throw std::runtime_error("cannot write '" + path + "': " + std::strerror(written ? errno : writeErrno));
    });
}

}  // namespace spbpm
