// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Files written so that a failure never leaves a half-written file behind.
#include <string>
#include <string_view>

#include "kinema/core/result.h"

namespace kinema {

/// Writes `bytes` to `path` through a temporary file in the same folder, renamed into place: a
/// failed write keeps any earlier file intact. Errors name the path.
Status write_file_atomically(const std::string& path, std::string_view bytes);
/// The whole file's bytes; the error names the path ("PATH: cannot open the file").
Result<std::string> read_whole_file(const std::string& path);

}  // namespace kinema
