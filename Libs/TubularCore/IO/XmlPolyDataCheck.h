#pragma once

// The checks a VTK XML polydata file (.vtp) must pass before vtkXMLPolyDataReader sees it, so
// that a damaged or hostile file is refused with a reason instead of crashing the reader or
// making it allocate what the file claims. Internal to IO/.

#include <string>

namespace tubular::detail
{

/// Checks the structure of the .vtp file held in `bytes`: one PolyData of pieces with counts
/// that are numbers, and for every data array that the data it announces (tuples x components
/// x word size, from the piece's counts) is what its header says and fits in the file: raw or
/// base64 appended data, inline binary or ASCII data, uncompressed or compressed (zlib, LZ4,
/// LZMA; the compressed sizes must fit in the file and the ratio must be one the compressor can
/// reach). Throws InvalidInputError (without the file name).
void checkXmlPolyData(const std::string& bytes);

} // namespace tubular::detail
