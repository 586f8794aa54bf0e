#pragma once
// agrl::base: HDF5 file images (H5Fget_file_image) made valid on disk.
// HDF5 1.10 clears the "open for writing" flag of a version 2 or 3
// superblock in the image without recomputing the superblock's checksum,
// so the image cannot be opened (HDF5: "incorrect metadata checksum").
// SealHdf5Image recomputes it: Jenkins' lookup3 over the superblock, as
// HDF5 computes its metadata checksums. Plain bytes: no HDF5 needed here.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace agrl::base {

inline uint32_t Lookup3(const uint8_t* k, size_t length, uint32_t initval) {
  auto rot = [](uint32_t x, int r) { return (x << r) | (x >> (32 - r)); };
  uint32_t a, b, c;
  a = b = c = 0xdeadbeef + static_cast<uint32_t>(length) + initval;
  auto mix = [&] {
    a -= c;
    a ^= rot(c, 4);
    c += b;
    b -= a;
    b ^= rot(a, 6);
    a += c;
    c -= b;
    c ^= rot(b, 8);
    b += a;
    a -= c;
    a ^= rot(c, 16);
    c += b;
    b -= a;
    b ^= rot(a, 19);
    a += c;
    c -= b;
    c ^= rot(b, 4);
    b += a;
  };
  auto final_ = [&] {
    c ^= b;
    c -= rot(b, 14);
    a ^= c;
    a -= rot(c, 11);
    b ^= a;
    b -= rot(a, 25);
    c ^= b;
    c -= rot(b, 16);
    a ^= c;
    a -= rot(c, 4);
    b ^= a;
    b -= rot(a, 14);
    c ^= b;
    c -= rot(b, 24);
  };
  while (length > 12) {
    a += k[0] + (static_cast<uint32_t>(k[1]) << 8) + (static_cast<uint32_t>(k[2]) << 16) +
         (static_cast<uint32_t>(k[3]) << 24);
    b += k[4] + (static_cast<uint32_t>(k[5]) << 8) + (static_cast<uint32_t>(k[6]) << 16) +
         (static_cast<uint32_t>(k[7]) << 24);
    c += k[8] + (static_cast<uint32_t>(k[9]) << 8) + (static_cast<uint32_t>(k[10]) << 16) +
         (static_cast<uint32_t>(k[11]) << 24);
    mix();
    length -= 12;
    k += 12;
  }
  switch (length) {
    case 12:
      c += static_cast<uint32_t>(k[11]) << 24;
      [[fallthrough]];
    case 11:
      c += static_cast<uint32_t>(k[10]) << 16;
      [[fallthrough]];
    case 10:
      c += static_cast<uint32_t>(k[9]) << 8;
      [[fallthrough]];
    case 9:
      c += k[8];
      [[fallthrough]];
    case 8:
      b += static_cast<uint32_t>(k[7]) << 24;
      [[fallthrough]];
    case 7:
      b += static_cast<uint32_t>(k[6]) << 16;
      [[fallthrough]];
    case 6:
      b += static_cast<uint32_t>(k[5]) << 8;
      [[fallthrough]];
    case 5:
      b += k[4];
      [[fallthrough]];
    case 4:
      a += static_cast<uint32_t>(k[3]) << 24;
      [[fallthrough]];
    case 3:
      a += static_cast<uint32_t>(k[2]) << 16;
      [[fallthrough]];
    case 2:
      a += static_cast<uint32_t>(k[1]) << 8;
      [[fallthrough]];
    case 1:
      a += k[0];
      break;
    case 0:
      return c;
  }
  final_();
  return c;
}

/// Recomputes the checksum of a version 2 or 3 superblock at the start of
/// `image`; other versions have none and are left as they are.
inline void SealHdf5Image(std::vector<char>& image) {
  if (image.size() < 12) return;
  auto* d = reinterpret_cast<uint8_t*>(image.data());
  const int version = d[8];
  if (version != 2 && version != 3) return;
  const size_t offsets = d[9];
  const size_t body = 12 + 4 * offsets;  // signature .. root object header address
  if (image.size() < body + 4) return;
  uint32_t sum = Lookup3(d, body, 0);
  for (int i = 0; i < 4; ++i)
    d[body + static_cast<size_t>(i)] = static_cast<uint8_t>(sum >> (8 * i));
}

}  // namespace agrl::base
