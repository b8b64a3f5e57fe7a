#pragma once
// zlib (RFC 1950) and Zstandard (RFC 8878) compression of byte buffers, for depth and label images, and base64
// (RFC 4648) text of bytes, for binary data inside JSON files.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace rgbd {

struct CodecError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Compresses `size` bytes at level 0 (store) to 9 (smallest); -1 = zlib's default (6).
std::vector<uint8_t> zlibCompress(const uint8_t* data, size_t size, int level);

/// Inflates a zlib stream that must expand to exactly `expected_size` bytes;
/// throws CodecError naming the problem otherwise (corrupt, short or long).
std::vector<uint8_t> zlibDecompress(const uint8_t* data, size_t size, size_t expected_size);

/// The same into `out` (`expected_size` bytes, e.g. an image's pixels): no extra copy.
void zlibDecompressInto(const uint8_t* data, size_t size, uint8_t* out, size_t expected_size);

/// Compresses `size` bytes as one Zstandard frame at `level` 1 (fastest) to 19 (smallest).
std::vector<uint8_t> zstdCompress(const uint8_t* data, size_t size, int level);

/// Decompresses one Zstandard frame that must expand to exactly `expected_size` bytes into
/// `out`; throws CodecError naming the problem otherwise (corrupt, short or long).
void zstdDecompressInto(const uint8_t* data, size_t size, uint8_t* out, size_t expected_size);

/// The standard alphabet with '=' padding, no line breaks.
std::string base64Encode(const std::vector<uint8_t>& bytes);
/// Throws CodecError on a character outside the alphabet or a length that is not a multiple of 4.
std::vector<uint8_t> base64Decode(const std::string& text);

}  // namespace rgbd
