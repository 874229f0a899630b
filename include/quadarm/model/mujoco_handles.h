#pragma once
// RAII owners of MuJoCo's C handles, so no mjModel or mjData is ever leaked or freed twice.
#include <mujoco/mujoco.h>

#include <memory>
#include <stdexcept>
#include <string>

namespace quadarm::model {

struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;
using MjDataPtr = std::unique_ptr<mjData, MjDataDeleter>;

// Thrown for a model file that is missing or does not compile; the message names the file.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Loads and compiles an MJCF file. Throws ModelError with MuJoCo's own message on failure.
MjModelPtr loadMjcf(const std::string& path);

// A fresh mjData for the model.
MjDataPtr makeData(const mjModel* m);

}  // namespace quadarm::model
