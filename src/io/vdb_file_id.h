/// @file vdb_file_id.h
/// @brief OpenVDB stamps every file with a random UUID; charmix replaces it with one
/// derived from the file's own bytes, so the same grids give a bit-identical file, and a
/// reader can tell a charmix file that lost or changed bytes since it was written.
#pragma once

#include <string>

namespace charmix {

/// Rewrites, in place, the 36-character UUID of the OpenVDB file at `path` (the header
/// field after magic, file version, library version and the grid-offsets flag) with a
/// name-based one: the content hash (core/content_hash.h) of every other byte of the
/// file, laid out as a version-8 UUID. @throws IoError when the file is not an OpenVDB file or cannot be rewritten.
/// `name` is the file errors name (the destination of a temporary), `path` when empty.
void stampVdbFileId(const std::string& path, const std::string& name = "");

/// What the UUID field of an OpenVDB file's bytes says about the rest of them.
enum class VdbFileId {
  kNone,      ///< no UUID where charmix's writer puts it (too short, or another layout)
  kForeign,   ///< a UUID charmix did not derive (OpenVDB's own are random, version 4)
  kMatches,   ///< charmix's id, equal to the content hash of the other bytes (or, for
              ///< files written before it, their SHA-256)
  kMismatch,  ///< charmix's id, but the other bytes are not those it was derived from
};

/// Checks the OpenVDB file open on `fd` (named `path` in errors) against the id
/// stampVdbFileId() gave it, streaming its bytes through the hash.
/// @throws InputError when it cannot be read.
VdbFileId checkVdbFileId(int fd, const std::string& path);

}  // namespace charmix
