#pragma once
// Reading a cache's frames back whole, to check them or to copy them into a new cache file.
#include <string>
#include <vector>

#include "weft/cache/hdf5_reader.hpp"
#include "weft/cache/hdf5_writer.hpp"

namespace weft::cache {

/// Reads the frames at `indices` (0-based, each < frame_count()) whole, with the numbers, times and statistics of
/// all frames, so that HDF5 checks each chunk's Fletcher-32 checksum. IoError naming the cache and the first frame
/// that fails.
void verify_frames(const Hdf5Reader& reader, const std::vector<int>& indices);

/// 0, 1, ..., count - 1
std::vector<int> first_indices(int count);

/// Writes the first `frames` frames of `reader`'s cache, with its metadata and statistics, to a new cache at `path`
/// (truncated) for `cloths`, and closes it. IoError naming the failing file.
void copy_cache(const Hdf5Reader& reader, const std::string& path, const std::vector<ClothTopology>& cloths,
                int frames);

}  // namespace weft::cache
