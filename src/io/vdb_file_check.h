/// @file vdb_file_check.h
/// @brief Validation of an OpenVDB file's bytes before OpenVDB reads them. OpenVDB trusts
/// the sizes and offsets it reads: past the end of a truncated file a string's length is
/// left uninitialised (openvdb::readString) and a string of up to 4 GB is allocated and
/// filled, which hung charmix-render on most cuts of a frame.vdb. With delayed loading, a
/// leaf that fails to load on first access (in a worker thread) stays marked out of core
/// with its file info freed (LeafBuffer::doLoad). Every reader of a `.vdb` in charmix calls
/// this first, then lets OpenVDB read without delayed loading.
#pragma once

#include <string>

namespace charmix {

/// Checks the OpenVDB file at `path` as bytes in memory, with every size bounded by the
/// file: the header (magic, a file format version this OpenVDB reads, grid offsets), the
/// file metadata, and each grid's descriptor and byte range [start, end), which must lie in
/// the file and follow each other. A file charmix wrote also carries a hash of its
/// bytes in its id (vdb_file_id.h), which must match, so any truncation or change of it is
/// caught. What passes holds every byte OpenVDB will seek to; the grids' contents are left
/// to OpenVDB.
/// @throws InputError naming the file ("truncated" with the byte counts where it is cut
/// short); UnsupportedError for an OpenVDB file written as a stream (no grid offsets) or
/// in a format version older than 218.
void checkVdbFile(const std::string& path);

/// Checks a VDB file charmix has just written to `tempPath` (for `path`) before it is
/// renamed into place: OpenVDB writes through a std::ofstream whose failures it does not
/// report, so a full disk or a file size limit left a cut file that was then committed.
/// @throws IoError naming `path` when the bytes do not hold the whole file.
void verifyWrittenVdb(const std::string& tempPath, const std::string& path);

}  // namespace charmix
