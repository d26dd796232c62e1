// The commit rule of every file the learner keeps in its run directory (checkpoints, replay
// segments and manifests): the bytes go to <path>.tmp, which is fsynced, renamed onto <path>,
// and the directory fsynced, so that a crash (kill -9, power loss) leaves either no file or the
// whole file, never a torn one. A failed write (a full disk: ENOSPC, EFBIG) removes the
// temporary file and leaves whatever was at <path> as it was.
// ReadWholeFile is the reading side every one of those files shares.
// Pure functions of the file system; thread-safe for distinct paths.
#pragma once

#include <string>
#include <string_view>

#include "common/util/status.h"

namespace cfsnav {

// kResourceExhausted when the disk refuses the bytes; the message names the path and errno.
Status WriteFileAtomically(const std::string& path, std::string_view bytes);

// The whole file; kNotFound naming the path (and errno) when it cannot be opened or read.
Expected<std::string> ReadWholeFile(const std::string& path);

// Free bytes for an unprivileged writer on the file system holding `path` (statvfs); -1 when
// it cannot be read.
int64_t FreeDiskBytes(const std::string& path);

}  // namespace cfsnav
