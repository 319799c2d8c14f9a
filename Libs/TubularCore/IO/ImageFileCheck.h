#pragma once

// The checks an image file must pass before ITK reads it: ITK reads a truncated NIfTI,
// MetaImage or gzip-compressed file as if it were whole (the missing voxels zero), accepts a
// header claiming any size, and turns a NaN or zero voxel size into 1 mm. Internal to IO/.

#include <cstdint>
#include <string>

namespace tubular::detail
{

/// Checks the header of a NRRD (.nrrd, .nhdr with its data file), NIfTI (.nii, .nii.gz) or
/// MetaImage (.mha, .mhd with its data file) image: sizes that are positive integers, voxel
/// sizes that are positive numbers, an origin that is numbers, and data (raw or compressed)
/// that hold at least the voxels the header announces. Files of other extensions pass.
/// Throws InvalidInputError (without the file name; naming a missing data file).
void checkImageFile(const std::string& path);

/// The number of bytes the zlib or gzip stream (one or more members) starting at `offset` in
/// `path` decompresses to. The whole stream is inflated and each member's checksum checked.
/// Throws InvalidInputError when the stream is damaged (a checksum that does not match, data
/// that do not decode) or holds `limit` bytes or more but ends before its checksum; a stream
/// cut short before `limit` gives the bytes it held. `whole`, when given, tells whether the
/// stream reached its end (a stream cut short, or damaged in a block header, does not).
std::uint64_t inflatedSize(const std::string& path, std::uint64_t offset, std::uint64_t limit,
                           bool* whole = nullptr);

} // namespace tubular::detail
