// roam_schema/errors.hpp — the one exception type of the host tools.
//
// Everything a user can get wrong (a scene file, a CSV file, an option value, an output path)
// is reported as an InputError whose message already names the place: `file: json.path: what`
// or `file:line: what`. The `roam` command prints it as `roam: error: <message>` and exits 2.
#ifndef ROAM_SCHEMA_ERRORS_HPP_INCLUDED
#define ROAM_SCHEMA_ERRORS_HPP_INCLUDED

#include <stdexcept>

namespace roam_host {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace roam_host

#endif  // ROAM_SCHEMA_ERRORS_HPP_INCLUDED
