// mat_integrity.hpp — the integrity of a MATLAB v5 file, checked before libmatio reads it.
// Private to roam_demonstrations.
#ifndef ROAM_DEMONSTRATIONS_MAT_INTEGRITY_HPP_INCLUDED
#define ROAM_DEMONSTRATIONS_MAT_INTEGRITY_HPP_INCLUDED

#include <cstdint>
#include <string>

namespace roam_host::detail {

/// Walks the top-level data elements of the MAT-file at `path` and inflates every compressed
/// one: InputError naming the file and the byte on a cut, a garbled stream or a structure
/// libmatio would misread (see mat_integrity.cpp). Returns the most bytes any one variable of
/// the file holds (inflated), the bound of check_claimed_sizes (matio_reader.hpp).
std::uintmax_t check_mat_file_integrity(const std::string& path);

}  // namespace roam_host::detail

#endif  // ROAM_DEMONSTRATIONS_MAT_INTEGRITY_HPP_INCLUDED
