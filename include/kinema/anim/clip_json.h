// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Kinema's own clip file: JSON, documented in docs/animation.md, with the JSON Schema
// docs/schema/clip.schema.json. It holds what glTF cannot: every interpolation and easing per key,
// Bezier handles and their types, extrapolation, colour spaces, markers, any property of any node.
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "kinema/anim/clip.h"
#include "kinema/core/result.h"

namespace kinema::anim {

/// Reads a clip from JSON text. Errors name the JSON path: "tracks[1].keys[3].time: expected a
/// number, found \"x\"" (the caller puts the file name in front).
Result<RawClip> clip_from_json_text(std::string_view text);
/// The same from parsed JSON.
Result<RawClip> clip_from_json(const nlohmann::json& j);
/// Reads a clip file; errors start with the file's path.
Result<RawClip> read_clip_file(const std::string& path);

/// The clip as JSON, writing only what differs from the defaults; clip_from_json reads it back to an
/// equal clip.
nlohmann::json clip_to_json(const RawClip& clip);
/// Writes the clip file atomically (a temporary file renamed over the target), so a failed write
/// leaves any earlier file intact.
Status write_clip_file(const std::string& path, const RawClip& clip);

}  // namespace kinema::anim
