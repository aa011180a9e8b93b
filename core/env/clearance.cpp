#include "core/env/clearance.h"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <vector>

#include "core/env/hollow_distance.h"

namespace cdhm::env {
namespace {

using Model = fcl::BVHModel<fcl::OBBRSSd>;

// The frame whose z runs along a → b, centred between them (FCL's cylinders and capsules).
fcl::Transform3d axisFrame(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  const Eigen::Vector3d d = b - a;
  const double n = d.norm();
  if (n > 0) tf.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), d / n).toRotationMatrix();
  tf.translation() = 0.5 * (a + b);
  return tf;
}

std::shared_ptr<fcl::CollisionGeometryd> meshGeometry(const TriangleMesh& mesh) {
  auto m = std::make_shared<Model>();
  std::vector<fcl::Triangle> tris;
  tris.reserve(mesh.triangles.size());
  for (const Eigen::Vector3i& t : mesh.triangles)
    tris.emplace_back(static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]), static_cast<std::size_t>(t[2]));
  m->beginModel(static_cast<int>(tris.size()), static_cast<int>(mesh.vertices.size()));
  m->addSubModel(mesh.vertices, tris);
  m->endModel();
  m->computeLocalAABB();
  return m;
}

// One solid in FCL: its geometry and where it is.
std::unique_ptr<fcl::CollisionObjectd> solidObject(const Solid& s, int segments) {
  std::shared_ptr<fcl::CollisionGeometryd> g;
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  switch (s.shape) {
    case Solid::Shape::kBox:
      g = std::make_shared<fcl::Boxd>(s.size_m);
      tf.linear() = s.rotation;
      tf.translation() = s.center_m;
      break;
    case Solid::Shape::kSphere:
      g = std::make_shared<fcl::Sphered>(s.radius_m);
      tf.translation() = s.center_m;
      break;
    case Solid::Shape::kCylinder:
      g = std::make_shared<fcl::Cylinderd>(s.radius_m, (s.to_m - s.from_m).norm());
      tf = axisFrame(s.from_m, s.to_m);
      break;
    case Solid::Shape::kCapsule:
      g = std::make_shared<fcl::Capsuled>(s.radius_m, (s.to_m - s.from_m).norm());
      tf = axisFrame(s.from_m, s.to_m);
      break;
    case Solid::Shape::kTube:
    case Solid::Shape::kTubeBend:
    case Solid::Shape::kMesh: g = meshGeometry(tessellate(s, segments)); break;
  }
  g->computeLocalAABB();
  auto obj = std::make_unique<fcl::CollisionObjectd>(g, tf);
  obj->computeAABB();
  return obj;
}

// What one part's query keeps while the broad phase offers it solids.
struct Query {
  fcl::CollisionObjectd* part = nullptr;
  const Eigen::Vector3d *axis_a = nullptr, *axis_b = nullptr;  // the part's capsule
  double radius = 0;
  const fcl::DistanceRequestd* request = nullptr;
  double best = std::numeric_limits<double>::infinity();
  int solid = -1;
  Eigen::Vector3d arm_point = Eigen::Vector3d::Zero(), solid_point = Eigen::Vector3d::Zero();
};

// Distance from p to the segment a → b.
double toSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d d = b - a;
  const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * d)).norm();
}

bool offer(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* data, double& dist) {
  Query& q = *static_cast<Query*>(data);
  fcl::CollisionObjectd* solid = o1 == q.part ? o2 : o1;
  fcl::DistanceResultd result;
  fcl::distance(q.part, solid, *q.request, result);
  double d = result.min_distance;
  Eigen::Vector3d pa = result.nearest_points[0], ps = result.nearest_points[1];
  if (d < 0) {
    // Overlapping: FCL's distance says only that (its signed distance, GJKSignedDistance, was seen
    // to loop for ever on a capsule deep in a sphere); the depth comes from its collision test.
    fcl::CollisionRequestd request(1, true);
    fcl::CollisionResultd contact;
    fcl::collide(q.part, solid, request, contact);
    d = 0;
    if (contact.numContacts() > 0) {
      d = -contact.getContact(0).penetration_depth;
      pa = ps = contact.getContact(0).pos;
    }
  } else if (std::abs(toSegment(ps, *q.axis_a, *q.axis_b) - q.radius) < std::abs(toSegment(pa, *q.axis_a, *q.axis_b) - q.radius)) {
    std::swap(pa, ps);  // FCL 0.7 gives a shape–mesh pair's points in the mesh–shape order
  }
  if (d < q.best) {
    q.best = d;
    q.solid = static_cast<int>(reinterpret_cast<std::intptr_t>(solid->getUserData()));
    q.arm_point = pa;
    q.solid_point = ps;
  }
  dist = q.best;
  return false;  // go on: another solid may be closer
}

bool hollow(const Solid& s) { return s.shape == Solid::Shape::kTube || s.shape == Solid::Shape::kTubeBend; }

// The distance between two axis-aligned boxes (0 when they overlap).
double boxDistance(const Eigen::AlignedBox3d& a, const Eigen::AlignedBox3d& b) {
  return ((a.min() - b.max()).cwiseMax(b.min() - a.max())).cwiseMax(0.0).norm();
}

}  // namespace

struct Clearance::Impl {
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> solids;
  std::vector<int> hollow;                      // tubes and bends: hollow_distance.h, not FCL
  std::vector<Eigen::AlignedBox3d> hollow_box;  // their bounds, to skip the far ones
  fcl::DynamicAABBTreeCollisionManagerd broadphase;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> parts;  // one capsule per part, lengths fixed
  fcl::DistanceRequestd request;
};

Clearance::Clearance(const Environment& environment, const model::ArmModel& arm, int segments)
    : m_env(environment), m_arm(arm), m_impl(std::make_unique<Impl>()) {
  Impl& m = *m_impl;
  for (std::size_t k = 0; k < m_env.solids.size(); ++k) {
    const Solid& s = m_env.solids[k];
    if (hollow(s)) {
      m.hollow.push_back(static_cast<int>(k));
      Eigen::AlignedBox3d box;
      for (const Eigen::Vector3d& v : tessellate(s, segments).vertices) box.extend(v);
      m.hollow_box.push_back(box);
      continue;
    }
    m.solids.push_back(solidObject(s, segments));
    m.solids.back()->setUserData(reinterpret_cast<void*>(static_cast<std::intptr_t>(k)));
  }
  std::vector<fcl::CollisionObjectd*> objects;
  for (auto& o : m.solids) objects.push_back(o.get());
  m.broadphase.registerObjects(objects);
  m.broadphase.setup();
  // The body's capsules keep their lengths; compute() only moves them.
  model::ArmPose pose;
  pose.resize(arm.joints());
  model::forwardKinematics(arm, Eigen::VectorXd::Zero(arm.angles()), 0.0, pose);
  ArmBody body;
  armBody(arm, pose, body);
  for (int p = 0; p < body.parts; ++p) {
    const Capsule& c = body.capsule[p];
    auto g = std::make_shared<fcl::Capsuled>(c.radius_m, (c.b - c.a).norm());
    m.parts.push_back(std::make_unique<fcl::CollisionObjectd>(g, axisFrame(c.a, c.b)));
  }
  m.request.enable_nearest_points = true;
  m.request.enable_signed_distance = false;  // overlaps: see offer()
  m.request.gjk_solver_type = fcl::GST_INDEP;  // libccd's wrapper allocates its shapes on every call
}

Clearance::~Clearance() = default;

void Clearance::compute(const ArmBody& body, ClearanceResult& out) {
  Impl& m = *m_impl;
  out.valid = true;
  out.distance_m = std::numeric_limits<double>::infinity();
  out.part = out.solid = -1;
  out.parts = body.parts;
  for (int p = 0; p < body.parts && p < static_cast<int>(m.parts.size()); ++p) {
    fcl::CollisionObjectd& obj = *m.parts[p];
    obj.setTransform(axisFrame(body.capsule[p].a, body.capsule[p].b));
    obj.computeAABB();
    Query q;
    q.part = &obj;
    q.axis_a = &body.capsule[p].a;
    q.axis_b = &body.capsule[p].b;
    q.radius = body.capsule[p].radius_m;
    q.request = &m.request;
    // The hollow solids first, each unless its bounds are farther than the nearest so far; then the
    // broad phase, which prunes every solid farther than that (the arm is usually inside a hollow).
    const Capsule& cap = body.capsule[p];
    const Eigen::Vector3d lo = cap.a.cwiseMin(cap.b).array() - cap.radius_m, hi = cap.a.cwiseMax(cap.b).array() + cap.radius_m;
    const Eigen::AlignedBox3d part_box(lo, hi);
    for (std::size_t h = 0; h < m.hollow.size(); ++h) {
      if (boxDistance(part_box, m.hollow_box[h]) >= q.best) continue;
      Eigen::Vector3d on_axis, on_solid;
      const double d = segmentToHollow(m_env.solids[static_cast<std::size_t>(m.hollow[h])], cap.a, cap.b, on_axis, on_solid) - cap.radius_m;
      if (d >= q.best) continue;
      q.best = d;
      q.solid = m.hollow[h];
      q.solid_point = on_solid;
      const Eigen::Vector3d towards = on_solid - on_axis;
      q.arm_point = towards.norm() > 1e-12 ? Eigen::Vector3d(on_axis + cap.radius_m * towards.normalized()) : on_axis;
    }
    if (!m.solids.empty()) m.broadphase.distance(&obj, &q, offer);
    out.part_distance_m[p] = q.best;
    out.part_solid[p] = q.solid;
    if (q.best < out.distance_m) {
      out.distance_m = q.best;
      out.part = p;
      out.solid = q.solid;
      out.arm_point = q.arm_point;
      out.solid_point = q.solid_point;
    }
  }
}

void Clearance::compute(const Eigen::Ref<const Eigen::VectorXd>& angles_rad, double feed_m, model::ArmPose& pose,
                        ArmBody& body, ClearanceResult& out) {
  model::forwardKinematics(m_arm, angles_rad, feed_m, pose);
  armBody(m_arm, pose, body);
  compute(body, out);
}

}  // namespace cdhm::env
