#include "pcl_haptic/io/json_output.h"

#include "pcl_haptic/io/pcd_stream.h"
#include "pcl_haptic/version.h"

#include <ostream>

namespace pcl_haptic {
namespace io {

nlohmann::json makeResult(const std::string& tool, const std::string& input) {
  return {{"tool", tool},
          {"version", PCL_HAPTIC_VERSION_STRING},
          {"schema", kJsonSchemaVersion},
          {"input", displayName(input)},
          {"units", "m"}};
}

void writeJson(const nlohmann::json& result, std::ostream& os) {
  // NaN/Inf are not JSON: nlohmann writes them as null, which readers handle; never emit a bare NaN.
  os << result.dump(2) << '\n';
  os.flush();
  if (!os) throw OutputError("cannot write the JSON result");
}

nlohmann::json superquadricToJson(const Superquadric& sq) {
  return {{"a", toJson(sq.a)},
          {"epsilon", toJson(sq.epsilon)},
          {"taper", toJson(sq.taper)},
          {"center", toJson(sq.center)},
          {"rotation", toJson(sq.rotation)}};
}

}  // namespace io
}  // namespace pcl_haptic
