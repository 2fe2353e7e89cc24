#pragma once
// HDF5 helpers shared by the cache writer and reader. Includes hdf5.h: include it from .cpp files only.
#include <hdf5.h>

#include <string>
#include <utility>

namespace weft::cache::detail {

/// Turns off HDF5's automatic printing of error stacks (lib/ never prints); safe to call repeatedly.
void silence_hdf5_errors();

/// The most specific message on the current HDF5 error stack, e.g. "No such file or directory".
std::string hdf5_error_reason();

/// An owned HDF5 identifier, closed by its H5?close function on destruction.
class Hid {
 public:
  using Closer = herr_t (*)(hid_t);
  Hid() = default;
  /// Takes ownership of `id` (negative means none).
  Hid(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  Hid(const Hid&) = delete;
  Hid& operator=(const Hid&) = delete;
  Hid(Hid&& other) noexcept : id_(std::exchange(other.id_, -1)), closer_(other.closer_) {}
  Hid& operator=(Hid&& other) noexcept {
    if (this != &other) {
      reset();
      id_ = std::exchange(other.id_, -1);
      closer_ = other.closer_;
    }
    return *this;
  }
  ~Hid() { reset(); }

  /// the raw identifier, negative if none
  hid_t get() const { return id_; }
  /// whether this holds an identifier
  bool is_valid() const { return id_ >= 0; }
  /// Closes the identifier, returning false on an HDF5 error.
  bool close() {
    if (id_ < 0) return true;
    const herr_t status = closer_(std::exchange(id_, -1));
    return status >= 0;
  }
  /// Closes the identifier, ignoring errors.
  void reset() { close(); }

 private:
  hid_t id_ = -1;
  Closer closer_ = nullptr;
};

/// a property list
inline Hid property_list(hid_t cls) { return Hid(H5Pcreate(cls), H5Pclose); }
/// a simple dataspace of `rank` dimensions
inline Hid simple_space(int rank, const hsize_t* dims, const hsize_t* max_dims = nullptr) {
  return Hid(H5Screate_simple(rank, dims, max_dims), H5Sclose);
}

}  // namespace weft::cache::detail
