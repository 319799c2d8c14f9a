#pragma once

// Digests that tell whether bytes changed: 64-bit FNV-1a as 16 hex digits. Not cryptographic:
// they find damage and changed inputs, not forgery.

#include <string>

namespace tubular
{

/// FNV-1a of a file's bytes, or of a folder's regular files (each name, then its bytes, in name
/// order; for DICOM series folders). Throws InvalidInputError naming what cannot be read.
std::string contentDigest(const std::string& path);

/// FNV-1a of a string.
std::string textDigest(const std::string& text);

} // namespace tubular
