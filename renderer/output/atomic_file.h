// All-or-nothing file output: readers of `path` see the old file or the complete
// new one, never a partial write, even if the writer throws or the process dies.
#pragma once
#include <functional>
#include <optional>
#include <string>

namespace spbpm {

/// Calls write(tmpPath) with tmpPath = path + ".tmp." + pid in the same folder,
/// flushes it to disk and renames it onto `path`. If `write` throws, the
/// temporary is removed, `path` is left untouched and the exception propagates.
void writeFileAtomically(const std::string& path,
                         const std::function<void(const std::string& tmpPath)>& write);

/// Renames `from` onto `to` and flushes the folder, so that the rename survives
/// a power cut. Throws std::runtime_error naming `to`.
void renameDurably(const std::string& from, const std::string& to);

/// writeFileAtomically for a text (or any bytes): throws std::runtime_error
/// naming path and the system's reason (a full disk, a file-size limit).
void writeTextFileAtomically(const std::string& path, const std::string& text);

/// The whole file as bytes; nullopt when it cannot be opened.
std::optional<std::string> readFileText(const std::string& path);

}  // namespace spbpm
