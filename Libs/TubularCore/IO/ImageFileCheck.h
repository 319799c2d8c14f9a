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

/// The number of bytes the zlib or gzip stream starting at `offset` in `path` decompresses to,
/// counted up to `limit` (the count stops there). Throws InvalidInputError when the stream is
/// damaged; a stream cut short gives the bytes it held.
std::uint64_t inflatedSize(const std::string& path, std::uint64_t offset, std::uint64_t limit);

} // namespace tubular::detail
