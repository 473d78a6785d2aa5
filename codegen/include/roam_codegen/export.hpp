// roam_codegen/export.hpp — learned models and scenes as C++ headers of constexpr tables.
//
// The generated header is plain data: constexpr arrays, one `roam::LearnedModel` (or
// `roam::SceneTable`) that points into them, a static_assert on the schema version the runtime
// reads, the source's data hash and the bounds the tables assume. The output is deterministic
// (same input, same bytes) so that it can be committed or regenerated at build time.
#ifndef ROAM_CODEGEN_EXPORT_HPP_INCLUDED
#define ROAM_CODEGEN_EXPORT_HPP_INCLUDED

#include "roam_schema/model.hpp"
#include "roam_schema/scene_io.hpp"

#include <cstddef>
#include <string>

namespace roam_codegen {

enum class ScalarType { float32, float64, q16_16 };

/// "float", "double" or "q16.16"; InputError naming --scalar otherwise.
ScalarType parse_scalar(const std::string& text);
const char* scalar_name(ScalarType type);

/// Bytes of the arrays a model's header puts into the firmware (the data the model object
/// points to; its kTableBytes): what a typical LASA model costs in flash, per scalar.
std::size_t table_bytes(const roam_host::ModelData& model, ScalarType scalar);

/// `name` becomes the namespace and the include guard; it must be a C++ identifier.
std::string model_header(const roam_host::ModelData& model, ScalarType scalar,
                         const std::string& name, const std::string& source);
std::string scene_header(const roam_host::AnyScene& scene, ScalarType scalar,
                         const std::string& name, const std::string& source);

}  // namespace roam_codegen

#endif  // ROAM_CODEGEN_EXPORT_HPP_INCLUDED
