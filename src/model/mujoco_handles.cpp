#include "quadarm/model/mujoco_handles.h"

#include <filesystem>

namespace quadarm::model {

MjModelPtr loadMjcf(const std::string& path) {
  if (!std::filesystem::exists(path)) {
    throw ModelError(path + ": model file not found");
  }
  char error[1024] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
  if (m == nullptr) {
    throw ModelError(path + ": MuJoCo could not load the model: " + error);
  }
  return MjModelPtr(m);
}

MjDataPtr makeData(const mjModel* m) {
  mjData* d = mj_makeData(m);
  if (d == nullptr) throw ModelError("mj_makeData failed");
  return MjDataPtr(d);
}

}  // namespace quadarm::model
