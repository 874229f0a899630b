#pragma once
// Checks for a path the tools are about to read: it must name a regular file. A FIFO would block
// the reader until killed, a device may never end, a directory is not a file; a path the system
// cannot resolve (a component longer than the filesystem allows, a loop of symlinks, no
// permission) is reported as what was found, never thrown as std::filesystem::filesystem_error.
#include <optional>
#include <string>

namespace quadarm::model {

// Empty when `path` names a regular file (symlinks followed); otherwise what was found there, for
// a message "expected a regular file, found <this>": "no file", "a directory", "a FIFO", "a
// character device", "a block device", "a socket", or the system's reason ("File name too long").
std::optional<std::string> notARegularFile(const std::string& path);

// Replaces line breaks and other control characters by spaces (runs of them by one space) and
// trims the ends, so that a message from a library (MuJoCo's load errors span 3-5 lines) or a
// value quoted from the input fits the one-line error format.
std::string oneLine(const std::string& text);

// True when `text` is well-formed UTF-8 (no overlong forms, no surrogates, nothing above
// U+10FFFF). JSON output (the metrics) must be UTF-8; a name that is not would fail only when
// the metrics are written, after the whole run, so the readers check it first.
bool isValidUtf8(const std::string& text);

}  // namespace quadarm::model
