// A zlib stream (RFC 1950) of one deflate block (RFC 1951) that codes runs only: each byte is a
// literal or starts a repeat of the byte 1 or 3 back (a run of one value, or of one RGB pixel),
// under Huffman codes made for the data. Filtered PNG scanlines of figures are mostly such runs
// (white margins, flat panels, colour bars): this finds them four times faster than a general
// matcher such as libdeflate's level 2, for files some 15% larger.
#pragma once

#include <cstddef>
#include <string>

#include "graspscope/overlays/export.hpp"

namespace graspscope::overlays {

// The zlib stream of data[0, size); any bytes, any size (empty gives a valid empty stream).
GRASPSCOPE_OVERLAYS_INTERNAL std::string run_deflate(const unsigned char* data, std::size_t size);

}  // namespace graspscope::overlays
