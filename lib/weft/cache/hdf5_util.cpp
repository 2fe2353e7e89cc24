#include "weft/cache/hdf5_util.hpp"

namespace weft::cache::detail {

void silence_hdf5_errors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

namespace {
herr_t take_first(unsigned n, const H5E_error2_t* error, void* out) {
  if (n == 0 && error->desc != nullptr) *static_cast<std::string*>(out) = error->desc;
  return 0;
}
}  // namespace

std::string hdf5_error_reason() {
  // Walking upward starts at the most specific error, where HDF5 quotes the system's message, if any.
  std::string desc;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, take_first, &desc);
  const std::string tag = "error message = '";
  const auto start = desc.find(tag);
  if (start != std::string::npos) {
    const auto end = desc.find('\'', start + tag.size());
    if (end != std::string::npos) return desc.substr(start + tag.size(), end - start - tag.size());
  }
  return desc.empty() ? std::string("unknown HDF5 error") : desc;
}

}  // namespace weft::cache::detail
