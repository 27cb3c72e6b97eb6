#include "common/robot/robot_description.hpp"

#include <fstream>
#include <functional>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <urdf_parser/urdf_parser.h>

namespace walk::robot {
namespace {

Eigen::Isometry3d toIsometry(const urdf::Pose& p) {
  // urdfdom's quaternion, not its rpy, fixes the rotation (rpy order is easy to get wrong).
  Eigen::Quaterniond quat(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
  x.linear() = quat.normalized().toRotationMatrix();
  x.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return x;
}

// Mass properties accumulated about the body origin, in body axes.
struct MassAccumulator {
  double mass = 0.0;
  Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia_origin = Eigen::Matrix3d::Zero();

  void add(double m, const Eigen::Vector3d& c, const Eigen::Matrix3d& i_com) {
    mass += m;
    first_moment += m * c;
    inertia_origin += i_com + m * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
  }
};

void checkInertial(const urdf::Link& link, const std::string& source) {
  if (!link.inertial) return;
  const urdf::Inertial& in = *link.inertial;
  const std::string where = source + ": link '" + link.name + "'";
  if (!(in.mass >= 0.0)) {
    std::ostringstream os;
    os << where << " has mass " << in.mass << " kg; expected a mass >= 0";
    throw ModelError(os.str());
  }
  Eigen::Matrix3d i;
  i << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(i);
  const Eigen::Vector3d p = eig.eigenvalues();
  const double tol = 1e-12 + 1e-9 * p.cwiseAbs().maxCoeff();
  if (p.minCoeff() < -tol) {
    std::ostringstream os;
    os << where << " has an inertia with principal moments (" << p.transpose()
       << ") kg m^2; expected all >= 0";
    throw ModelError(os.str());
  }
  for (int k = 0; k < 3; ++k) {
    if (p(k) > p((k + 1) % 3) + p((k + 2) % 3) + tol) {
      std::ostringstream os;
      os << where << " has an inertia with principal moments (" << p.transpose()
         << ") kg m^2 that break the triangle inequality (each must be <= the sum of the other two)";
      throw ModelError(os.str());
    }
  }
}

}  // namespace

double RobotDescription::totalMass() const {
  double m = 0.0;
  for (const auto& b : bodies) m += b.mass;
  return m;
}

int RobotDescription::frameIndex(const std::string& frame) const {
  for (size_t k = 0; k < frames.size(); ++k)
    if (frames[k].name == frame) return static_cast<int>(k);
  throw ModelError("robot '" + name + "' has no link/frame named '" + frame + "'");
}

int RobotDescription::jointIndex(const std::string& joint) const {
  for (size_t k = 1; k < bodies.size(); ++k)
    if (bodies[k].joint == joint) return static_cast<int>(k) - 1;
  throw ModelError("robot '" + name + "' has no moving joint named '" + joint + "'");
}

const CollisionBox& RobotDescription::collisionBox(const std::string& link) const {
  for (const auto& b : boxes)
    if (b.link == link) return b;
  throw ModelError("robot '" + name + "': link '" + link + "' has no <collision> box");
}

RobotDescription loadUrdfFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ModelError("cannot open URDF file '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseUrdf(ss.str(), path);
}

RobotDescription parseUrdf(const std::string& xml, const std::string& source) {
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  if (!model) throw ModelError(source + ": URDF parse error (see the urdfdom message above)");
  const urdf::LinkConstSharedPtr root = model->getRoot();
  if (!root) throw ModelError(source + ": URDF has no root link");

  RobotDescription d;
  d.name = model->getName();
  std::vector<MassAccumulator> acc;

  // Welded links land on the body of their nearest moving ancestor, at pose x_body_link.
  std::function<void(const urdf::Link&, int, const Eigen::Isometry3d&)> visit =
      [&](const urdf::Link& link, int body, const Eigen::Isometry3d& x_body_link) {
        checkInertial(link, source);
        d.bodies[static_cast<size_t>(body)].links.push_back(link.name);
        d.frames.push_back({link.name, body, x_body_link});
        if (link.inertial && link.inertial->mass > 0.0) {
          const urdf::Inertial& in = *link.inertial;
          const Eigen::Isometry3d x_body_inertial = x_body_link * toIsometry(in.origin);
          Eigen::Matrix3d i;
          i << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
          const Eigen::Matrix3d r = x_body_inertial.linear();
          acc[static_cast<size_t>(body)].add(in.mass, x_body_inertial.translation(),
                                             r * i * r.transpose());
        }
        for (const auto& c : link.collision_array) {
          if (!c || !c->geometry || c->geometry->type != urdf::Geometry::BOX) continue;
          const auto* box = dynamic_cast<const urdf::Box*>(c->geometry.get());
          if (!box) continue;
          d.boxes.push_back({link.name, body, x_body_link * toIsometry(c->origin),
                             Eigen::Vector3d(box->dim.x, box->dim.y, box->dim.z)});
        }
        const auto addShapes = [&](const auto& elements) {
          bool any = false;
          for (const auto& e : elements) {
            if (!e || !e->geometry) continue;
            VisualShape v;
            v.link = link.name;
            v.link_to_shape = toIsometry(e->origin);
            if (const auto* b = dynamic_cast<const urdf::Box*>(e->geometry.get())) {
              v.kind = VisualShape::Kind::Box;
              v.size = Eigen::Vector3d(b->dim.x, b->dim.y, b->dim.z);
            } else if (const auto* c = dynamic_cast<const urdf::Cylinder*>(e->geometry.get())) {
              v.kind = VisualShape::Kind::Cylinder;
              v.size = Eigen::Vector3d(2.0 * c->radius, 2.0 * c->radius, c->length);
            } else if (const auto* sp = dynamic_cast<const urdf::Sphere*>(e->geometry.get())) {
              v.kind = VisualShape::Kind::Sphere;
              v.size = Eigen::Vector3d::Constant(2.0 * sp->radius);
            } else {
              continue;
            }
            d.visuals.push_back(v);
            any = true;
          }
          return any;
        };
        if (!addShapes(link.visual_array)) addShapes(link.collision_array);
        for (const auto& joint : link.child_joints) {
          const urdf::LinkConstSharedPtr child = model->getLink(joint->child_link_name);
          const Eigen::Isometry3d x_link_child = toIsometry(joint->parent_to_joint_origin_transform);
          if (joint->type == urdf::Joint::FIXED) {
            visit(*child, body, x_body_link * x_link_child);
            continue;
          }
          BodyDescription b;
          b.name = child->name;
          b.parent = body;
          b.joint = joint->name;
          b.parent_to_joint = x_body_link * x_link_child;
          switch (joint->type) {
            case urdf::Joint::REVOLUTE: b.type = JointType::Revolute; break;
            case urdf::Joint::CONTINUOUS: b.type = JointType::Continuous; break;
            case urdf::Joint::PRISMATIC: b.type = JointType::Prismatic; break;
            default:
              throw ModelError(source + ": joint '" + joint->name + "' to link '" + child->name +
                               "' has an unsupported type; expected revolute, continuous, "
                               "prismatic or fixed");
          }
          const Eigen::Vector3d axis(joint->axis.x, joint->axis.y, joint->axis.z);
          if (axis.norm() < 1e-9)
            throw ModelError(source + ": joint '" + joint->name + "' has a zero axis");
          b.axis = axis.normalized();
          if (joint->limits) {
            b.limits = {joint->limits->lower, joint->limits->upper, joint->limits->velocity,
                        joint->limits->effort};
          }
          d.bodies.push_back(b);
          acc.emplace_back();
          visit(*child, static_cast<int>(d.bodies.size()) - 1, Eigen::Isometry3d::Identity());
        }
      };

  BodyDescription rb;
  rb.name = root->name;
  d.bodies.push_back(rb);
  acc.emplace_back();
  visit(*root, 0, Eigen::Isometry3d::Identity());

  for (size_t k = 0; k < d.bodies.size(); ++k) {
    BodyDescription& b = d.bodies[k];
    const MassAccumulator& a = acc[k];
    if (!(a.mass > 0.0)) {
      throw ModelError(source + ": link '" + b.name + "' (a moving body" +
                       (b.links.size() > 1 ? " with its welded links" : "") +
                       ") has no mass; expected a mass > 0 on every body that moves");
    }
    b.mass = a.mass;
    b.com = a.first_moment / a.mass;
    b.inertia_com = a.inertia_origin -
                    a.mass * (b.com.squaredNorm() * Eigen::Matrix3d::Identity() - b.com * b.com.transpose());
  }
  return d;
}

}  // namespace walk::robot
