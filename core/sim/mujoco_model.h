#pragma once
// RAII ownership of a MuJoCo model and its data, loaded from MJCF text in memory.

#include <mujoco/mujoco.h>

#include <memory>
#include <string>

namespace cdhm::sim {

/// A compiled MuJoCo model with one mjData. Not copyable; movable.
class MujocoModel {
 public:
  /// Compiles `mjcf`; throws std::runtime_error with MuJoCo's message if it does not compile.
  explicit MujocoModel(const std::string& mjcf);

  mjModel* model() const { return m_model.get(); }
  mjData* data() const { return m_data.get(); }

  /// Address in qpos / qvel of the joint called `name`; throws if there is none.
  int qposAddress(const char* name) const;
  int dofAddress(const char* name) const;

 private:
  struct ModelDeleter {
    void operator()(mjModel* m) const { mj_deleteModel(m); }
  };
  struct DataDeleter {
    void operator()(mjData* d) const { mj_deleteData(d); }
  };
  int jointId(const char* name) const;
  std::unique_ptr<mjModel, ModelDeleter> m_model;
  std::unique_ptr<mjData, DataDeleter> m_data;
};

}  // namespace cdhm::sim
