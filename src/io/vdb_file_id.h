/// @file vdb_file_id.h
/// @brief OpenVDB stamps every file with a random UUID; charmix replaces it with one
/// derived from the file's own bytes, so the same grids give a bit-identical file.
#pragma once

#include <string>

namespace charmix {

/// Rewrites, in place, the 36-character UUID of the OpenVDB file at `path` (the header
/// field after magic, file version, library version and the grid-offsets flag) with a
/// name-based one: the SHA-256 of every other byte of the file, laid out as a version-8
/// UUID. @throws IoError when the file is not an OpenVDB file or cannot be rewritten.
void stampVdbFileId(const std::string& path);

}  // namespace charmix
