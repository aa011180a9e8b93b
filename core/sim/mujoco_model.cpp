#include "core/sim/mujoco_model.h"

#include <cstring>
#include <stdexcept>

namespace cdhm::sim {

MujocoModel::MujocoModel(const std::string& mjcf) {
  // MuJoCo 2.2 loads XML from a virtual file system; the VFS is large (≈1 MB), so it lives on the heap.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "cdhm_arm.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(mjcf.size())) != 0)
    throw std::runtime_error("MuJoCo: cannot create the in-memory model file");
  const int index = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[index], mjcf.data(), mjcf.size());
  char error[1000] = "";
  m_model.reset(mj_loadXML(name, vfs.get(), error, sizeof(error)));
  mj_deleteVFS(vfs.get());
  if (!m_model) throw std::runtime_error(std::string("MuJoCo rejected the generated arm model: ") + error);
  m_data.reset(mj_makeData(m_model.get()));
  if (!m_data) throw std::runtime_error("MuJoCo: cannot allocate the model data");
}

int MujocoModel::jointId(const char* name) const {
  const int id = mj_name2id(m_model.get(), mjOBJ_JOINT, name);
  if (id < 0) throw std::runtime_error(std::string("MuJoCo model has no joint ") + name);
  return id;
}

int MujocoModel::qposAddress(const char* name) const { return m_model->jnt_qposadr[jointId(name)]; }
int MujocoModel::dofAddress(const char* name) const { return m_model->jnt_dofadr[jointId(name)]; }

}  // namespace cdhm::sim
