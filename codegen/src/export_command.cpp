#include "roam_codegen/export_command.hpp"

#include "roam_codegen/export.hpp"
#include "roam_schema/atomic_file.hpp"
#include "roam_schema/errors.hpp"
#include "roam_schema/model.hpp"
#include "roam_schema/scene_io.hpp"

namespace roam_codegen {

void run_export(const ExportOptions& o, std::ostream& log) {
  if (o.model.empty() == o.scene.empty()) throw roam_host::InputError("roam export: give exactly one of --model and --scene");
  const ScalarType scalar = parse_scalar(o.scalar);
  std::string text;
  if (!o.model.empty()) {
    text = model_header(roam_host::read_model_file(o.model), scalar, o.name, o.model);
  } else {
    text = scene_header(roam_host::load_scene(o.scene), scalar, o.name, o.scene);
  }
  roam_host::write_text_file_atomically(o.out, text);
  log << "roam export: wrote " << o.out << " (" << text.size() << " bytes, " << scalar_name(scalar) << ")\n";
}

}  // namespace roam_codegen
